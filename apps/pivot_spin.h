#ifndef CISCAL_APPS_PIVOT_SPIN_H_
#define CISCAL_APPS_PIVOT_SPIN_H_

#include <optional>
#include <string>
#include <vector>

#include "apps/pivot_input.h"
#include "apps/pivot_report.h"
#include "ciscal/solvers/spin_axis.h"
#include "ciscal/solvers/spin_axis_plus.h"

namespace ciscal {

// pivot_app --spin: the shaft axis from a spin recording of the same tool
// (solvers/spin_axis.h), with the pivot's tip the full tool-tip frame in
// PLUS's convention (solvers/tool_tip_frame.h).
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

// The spin recording named by --spin, read as --poses is (--pose_format,
// --transform, --tool), and its calibration with the pivot's tip `tip_mm`
// (tool frame of `pivot`); nullopt without --spin. Throws InputError when
// the pivot is not a pose recording (the spin's tool frame must be the
// tracker's, as the pivot's) or the spin recording is refused.
std::optional<SpinCalibration> SpinCalibrationFromFlags(const PivotInput& pivot,
                                                        const Vec3& tip_mm);

// The spin recording's path when --spin is given, for the inputs that
// --output must not overwrite.
std::vector<std::string> SpinInputs();

std::string SpinReportText(const SpinCalibration& spin);
// The report's "spin" field.
JsonField SpinReportJson(const SpinCalibration& spin);

}  // namespace ciscal

#endif  // CISCAL_APPS_PIVOT_SPIN_H_
