#ifndef CISCAL_CALIB_CALIBRATION_OUTPUT_H_
#define CISCAL_CALIB_CALIBRATION_OUTPUT_H_

#include <optional>
#include <string>
#include <vector>

#include "ciscal/core/calibration_writers.h"

namespace ciscal {

// A calibration written as the software that uses it loads it
// (ciscal/core/calibration_writers.h), or the JSON report.
struct OutputRequest {
  std::string path;
  CalibrationFormat format = CalibrationFormat::kJson;
  std::string from_frame, to_frame;  // PLUS frame names of the tip transform
};

// Checks the request before anything is computed: a bad frame name, or an
// output that is one of `inputs` (or inside a folder of matrices read)
// throws InputError.
void CheckOutputRequest(const OutputRequest& request,
                        const std::vector<std::string>& inputs);

// Writes the file whole (or nothing): the tip in the tool frame with the
// fit's RMS residual, and the tip frame's rotation when a shaft axis was
// calibrated (pivot_app --spin), or `json_report` for kJson. `source` goes
// into the file's comment. Returns the line to print about it.
std::string WriteOutput(
    const OutputRequest& request, const Vec3& tip_mm, double rms_mm,
    const std::string& source, const std::string& json_report,
    const std::vector<std::string>& inputs,
    const std::optional<Eigen::Matrix3d>& tip_rotation = std::nullopt);

}  // namespace ciscal

#endif  // CISCAL_CALIB_CALIBRATION_OUTPUT_H_
