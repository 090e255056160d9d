#ifndef CISCAL_CALIB_SPIN_CALIBRATION_H_
#define CISCAL_CALIB_SPIN_CALIBRATION_H_

#include <string>
#include <utility>
#include <vector>

#include "ciscal/calib/pivot_recording.h"
#include "ciscal/solvers/spin/spin_axis.h"
#include "ciscal/solvers/spin/spin_axis_plus.h"

namespace ciscal {

// The shaft axis from a spin recording of the tool
// (ciscal/solvers/spin/spin_axis.h) and, with the pivot's tip, the full
// tool-tip frame in PLUS's convention (ciscal/solvers/spin/tool_tip_frame.h).
struct SpinCalibration {
  std::string source;
  std::vector<std::string> notes;  // of the reader (skipped frames, ...)
  SpinAxisEstimate estimate;       // the headline axis
  PlusSpinAxis plus;               // PLUS's closed form, for comparison
  Vec3 shaft_axis = Vec3::Zero();  // unit, tool frame, tip toward markers
  double plus_angle_deg = 0.0;     // between PLUS's axis and the headline
  Eigen::Matrix3d tip_rotation = Eigen::Matrix3d::Identity();  // tip->tool
  Vec3 tip_mm = Vec3::Zero();
  // Checks of the pivot against the spin: how far the marker origin lies
  // from the shaft line through the tip, and the RMS distance of the
  // pivot's tip F_k t from its mean over the spin (a tip off the shaft
  // circles).
  double marker_origin_off_shaft_mm = 0.0;
  double tip_motion_rms_mm = 0.0;
};

// The spin recording's calibration with the pivot's tip `tip_mm` (tool
// frame of the pivot recording). Throws InputError, prefixed with the spin
// recording's path, when the spin motion is refused.
SpinCalibration CalibrateSpin(const SpinRecording& spin, const Vec3& tip_mm,
                              const SpinOptions& options);

std::string SpinReportText(const SpinCalibration& spin);
// The report's "spin" field: its name and its value, already JSON.
std::pair<std::string, std::string> SpinReportJson(const SpinCalibration& spin);

}  // namespace ciscal

#endif  // CISCAL_CALIB_SPIN_CALIBRATION_H_
