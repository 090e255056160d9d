#include "ciscal/calib/calibration_output.h"

#include <filesystem>

#include "ciscal/core/error.h"
#include "ciscal/core/text_reader.h"

namespace ciscal {
namespace {

// Whether `path` would land inside the folder `folder`.
bool IsInside(const std::string& path, const std::string& folder) {
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error)) return false;
  const auto parent = std::filesystem::weakly_canonical(
      std::filesystem::absolute(path).parent_path(), error);
  return !error && std::filesystem::equivalent(parent, folder, error);
}

}  // namespace

void CheckOutputRequest(const OutputRequest& request,
                        const std::vector<std::string>& inputs) {
  for (const std::string& input : inputs) {
    if (IsInside(request.path, input)) {
      throw InputError(request.path + ": inside the folder of matrices " +
                       QuoteForMessage(input, 200) +
                       " that this run reads; choose another output");
    }
  }
  // Refuses an input now, before anything is computed; bad frame names too.
  if (request.format != CalibrationFormat::kJson) {
    TipCalibration probe;
    probe.from_frame = request.from_frame;
    probe.to_frame = request.to_frame;
    FormatCalibration(request.format, probe);
  }
  RefuseToOverwriteInput(request.path, inputs);
}

std::string WriteOutput(const OutputRequest& request, const Vec3& tip_mm,
                        double rms_mm, const std::string& source,
                        const std::string& json_report,
                        const std::vector<std::string>& inputs,
                        const std::optional<Eigen::Matrix3d>& tip_rotation) {
  std::string content = json_report;
  if (request.format != CalibrationFormat::kJson) {
    TipCalibration calibration;
    calibration.tip_mm = tip_mm;
    if (tip_rotation) {
      calibration.rotation = *tip_rotation;
      calibration.rotation_calibrated = true;
    }
    calibration.error_mm = rms_mm;
    calibration.from_frame = request.from_frame;
    calibration.to_frame = request.to_frame;
    calibration.date = CurrentPlusDate();
    calibration.source = source;
    content = FormatCalibration(request.format, calibration);
  }
  WriteCalibrationOutput(request.path, content, inputs);
  return "calibration written to " + request.path + " (" +
         CalibrationFormatName(request.format) + ")\n";
}

}  // namespace ciscal
