#include <gflags/gflags.h>

#include "apps/app_main.h"
#include "apps/pivot_flags.h"
#include "ciscal/core/error.h"

DEFINE_string(output, "",
              "Write the calibration to FILE: a PLUS <Transform> element "
              "(.xml), an ITK/3D Slicer transform (.tfm), a 4x4 matrix (.txt, "
              ".4x4) or the JSON report (.json); see --output_format.");
DEFINE_string(output_format, "",
              ciscal::HelpText("Format of --output: " +
                               ciscal::CalibrationFormatNames() +
                               " (default: from the extension)."));
DEFINE_string(from_frame, "StylusTip",
              "PLUS frame names of the tip transform in --output: From.");
DEFINE_string(to_frame, "Stylus", "... and To (the tracked tool's frame).");

namespace ciscal {

std::optional<OutputRequest> OutputRequestFromFlags(
    const std::vector<std::string>& inputs) {
  if (FLAGS_output.empty()) {
    if (!FLAGS_output_format.empty()) {
      throw InputError("--output_format needs --output=FILE");
    }
    return std::nullopt;
  }
  OutputRequest request;
  request.path = FLAGS_output;
  request.format = FLAGS_output_format.empty()
                       ? CalibrationFormatFromPath(FLAGS_output)
                       : ParseCalibrationFormat(FLAGS_output_format);
  request.from_frame = FLAGS_from_frame;
  request.to_frame = FLAGS_to_frame;
  CheckOutputRequest(request, inputs);
  return request;
}

void CheckReportCommandLine(const std::vector<std::string>& args,
                            const std::string& format) {
  if (!args.empty()) {
    throw InputError("unexpected argument \"" + args[0] + "\" (see --help)");
  }
  if (format != "text" && format != "json") {
    throw InputError("unknown --format \"" + format + "\"; valid: text, json");
  }
}

}  // namespace ciscal
