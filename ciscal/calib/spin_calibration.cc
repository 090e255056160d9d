#include "ciscal/calib/spin_calibration.h"

#include <cmath>

#include "ciscal/core/error.h"
#include "ciscal/core/json_util.h"
#include "ciscal/core/string_util.h"
#include "ciscal/solvers/spin/tool_tip_frame.h"

namespace ciscal {
namespace {

std::string Vector(const Vec3& v, const char* format = "%.6f") {
  return StringPrintf(format, v.x()) + " " + StringPrintf(format, v.y()) + " " +
         StringPrintf(format, v.z());
}

const char* UncertaintyName(const SpinAxisEstimate& e) {
  return e.headline_correlated ? "correlation-aware" : "independent frames";
}

}  // namespace

SpinCalibration CalibrateSpin(const SpinRecording& recording,
                              const Vec3& tip_mm, const SpinOptions& options) {
  SpinAxisOptions axis_options;
  axis_options.spin = options;
  axis_options.spin.Validate();
  SpinCalibration spin;
  spin.source = recording.source;
  spin.notes = recording.notes;
  spin.tip_mm = tip_mm;
  try {
    spin.estimate = EstimateSpinAxis(recording.poses, axis_options);
    spin.plus = EstimateSpinAxisPlus(recording.poses, axis_options.spin);
    spin.tip_rotation = PlusToolTipRotation(spin.estimate.axis, tip_mm);
  } catch (const InputError& e) {
    throw InputError(recording.path + ": " + e.what());
  }
  spin.shaft_axis = -spin.tip_rotation.col(2);
  spin.plus_angle_deg = AxisAngleDeg(spin.plus.axis, spin.shaft_axis);
  spin.marker_origin_off_shaft_mm =
      (tip_mm - tip_mm.dot(spin.shaft_axis) * spin.shaft_axis).norm();
  Vec3 mean = Vec3::Zero();
  for (const Rigid3& pose : recording.poses) mean += pose * tip_mm;
  mean /= recording.poses.size();
  double squared = 0.0;
  for (const Rigid3& pose : recording.poses) {
    squared += (pose * tip_mm - mean).squaredNorm();
  }
  spin.tip_motion_rms_mm = std::sqrt(squared / recording.poses.size());
  return spin;
}

std::string SpinReportText(const SpinCalibration& spin) {
  const SpinAxisEstimate& e = spin.estimate;
  std::string out = "Spin calibration (shaft axis) from " + spin.source + "\n";
  for (const std::string& note : spin.notes) out += "  note: " + note + "\n";
  out += StringPrintf(
      "  %d frames, twist %.1f deg about the shaft, shaft tilt %.3f deg "
      "RMS\n",
      e.num_frames, e.motion.spin_range_deg, e.residual_rms_deg);
  out += "  shaft axis (tool frame, tip toward markers): " +
         Vector(spin.shaft_axis) + "\n";
  out += StringPrintf(
      "  axis uncertainty: 95%% radius %.3f deg, sigma %.3f deg (%s; %.0f "
      "effective frames of %d; independent-frame radius %.3f deg)\n",
      e.headline.radius_95_deg, e.headline.sigma_deg, UncertaintyName(e),
      e.effective_frames, e.num_frames, e.independent.radius_95_deg);
  out += StringPrintf(
      "  PLUS's closed form: %.3f deg from this axis (its error %.3g)\n",
      spin.plus_angle_deg, spin.plus.error);
  out += StringPrintf(
      "  checks: marker origin %.2f mm off the shaft; pivot tip moved %.3f "
      "mm RMS during the spin\n",
      spin.marker_origin_off_shaft_mm, spin.tip_motion_rms_mm);
  out +=
      "  tool-tip frame (tip to tool; PLUS's convention: -Z from the tip "
      "toward the marker origin, X the tool's X across the shaft):\n";
  const Eigen::Matrix4d m = MakeRigid(spin.tip_rotation, spin.tip_mm).matrix();
  for (int row = 0; row < 4; ++row) {
    out += StringPrintf("    %10.6f %10.6f %10.6f %12.4f\n", m(row, 0),
                        m(row, 1), m(row, 2), m(row, 3));
  }
  return out;
}

std::pair<std::string, std::string> SpinReportJson(
    const SpinCalibration& spin) {
  const SpinAxisEstimate& e = spin.estimate;
  std::vector<double> matrix;
  const Eigen::Matrix4d m = MakeRigid(spin.tip_rotation, spin.tip_mm).matrix();
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 4; ++col) matrix.push_back(m(row, col));
  }
  const std::vector<std::pair<std::string, std::string>> fields = {
      {"input", JsonString(spin.source)},
      {"frames", JsonNumber(e.num_frames)},
      {"spin_range_deg", JsonNumber(e.motion.spin_range_deg)},
      {"tilt_rms_deg", JsonNumber(e.residual_rms_deg)},
      {"shaft_axis", JsonArray(spin.shaft_axis)},
      {"axis_sigma_deg", JsonNumber(e.headline.sigma_deg)},
      {"axis_radius_95_deg", JsonNumber(e.headline.radius_95_deg)},
      {"axis_uncertainty", JsonString(UncertaintyName(e))},
      {"axis_radius_95_deg_independent",
       JsonNumber(e.independent.radius_95_deg)},
      {"axis_radius_95_deg_correlated", JsonNumber(e.correlated.radius_95_deg)},
      {"effective_frames", JsonNumber(e.effective_frames)},
      {"plus_axis", JsonArray(spin.plus.axis)},
      {"plus_error", JsonNumber(spin.plus.error)},
      {"plus_angle_deg", JsonNumber(spin.plus_angle_deg)},
      {"marker_origin_off_shaft_mm",
       JsonNumber(spin.marker_origin_off_shaft_mm)},
      {"tip_motion_rms_mm", JsonNumber(spin.tip_motion_rms_mm)},
      {"convention",
       JsonString("PLUS: -Z from the tip toward the marker origin; X the "
                  "tool's X across the shaft (the tool's Y when the shaft is "
                  "within 20 degrees of X); Y = Z x X")},
      {"tip_to_tool", JsonArray(matrix)},
      {"notes", JsonArray(spin.notes)},
  };
  std::string object = "{\n";
  for (size_t i = 0; i < fields.size(); ++i) {
    object += "    " + JsonString(fields[i].first) + ": " + fields[i].second +
              (i + 1 < fields.size() ? ",\n" : "\n");
  }
  return {"spin", object + "  }"};
}

}  // namespace ciscal
