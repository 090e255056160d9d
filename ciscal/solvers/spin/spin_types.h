#ifndef CISCAL_SOLVERS_SPIN_TYPES_H_
#define CISCAL_SOLVERS_SPIN_TYPES_H_

#include <Eigen/Core>
#include <vector>

#include "ciscal/core/point_cloud.h"

namespace ciscal {

// Spin calibration: a recording of the tool twisted about
// its shaft with the tip in a divot gives the shaft axis in the tool frame.
// The estimators: ciscal/solvers/spin/spin_axis_plus.h (PLUS's closed form) and
// ciscal/solvers/spin/spin_axis.h (the fixed-shaft model, with its
// uncertainty); the tool-tip frame they give with a pivot:
// ciscal/solvers/spin/tool_tip_frame.h.

// What a spin recording must show.
struct SpinOptions {
  int min_frames = 10;  // PLUS refuses fewer than 10
  // The twist about the shaft, largest minus smallest (unwrapped), must
  // reach this. PLUS asks for 15 degrees of any rotation; the axis'
  // uncertainty grows as the twist shrinks (about 1 / range for small
  // ones), so this asks for twice that of twist.
  double min_spin_deg = 30.0;
  // The shaft's RMS tilt from its mean direction must stay below this: a
  // recording that tilts the tool more is a pivot, not a spin.
  double max_tilt_deg = 10.0;

  // Throws InputError unless min_frames >= 3, min_spin_deg in [0, 360],
  // max_tilt_deg in (0, 90].
  void Validate() const;
};

// How a recording moved about an axis a (tool frame).
struct SpinMotion {
  double spin_range_deg = 0.0;  // twist about a, max - min, unwrapped
  // d = the normalised mean of R_k a (tracker frame), and the RMS angle
  // between R_k a and d.
  Vec3 shaft_direction = Vec3::Zero();
  double tilt_rms_deg = 0.0;
};

// CHECKs a nonempty recording and a unit axis.
SpinMotion MeasureSpinMotion(const std::vector<Rigid3>& poses,
                             const Vec3& axis);

// Throws InputError unless the recording has options.min_frames frames.
void CheckSpinFrames(const std::vector<Rigid3>& poses,
                     const SpinOptions& options);
// Throws InputError when the motion is too little spin or too much tilt.
void CheckSpinMotion(const SpinMotion& motion, const SpinOptions& options);

// The uncertainty of an estimated axis a: the covariance (rad^2) of its
// error in the tangent plane, coordinates along the columns of `basis`
// (unit, orthogonal to a and to each other). The 95% region is the ellipse
// e^T covariance^-1 e <= quantile_95 (chi^2_2(0.95) = 5.991 for independent
// frames, Hotelling's for a correlation-aware covariance).
struct AxisUncertainty {
  bool valid = false;
  Eigen::Matrix<double, 3, 2> basis = Eigen::Matrix<double, 3, 2>::Zero();
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  double quantile_95 = 5.991;
  double sigma_deg = 0.0;      // RMS angular error, sqrt(trace)
  double radius_95_deg = 0.0;  // the 95% ellipse's largest semi-axis
};

// chi^2_2(0.95) = -2 ln 0.05.
constexpr double kChiSquare2Dof95 = 5.991464547107979;

// Hotelling's 95% quantile for a 2D region whose covariance has nu degrees
// of freedom: 2 nu / (nu - 1) F_{2, nu - 1}(0.95) = nu (20^(2 / (nu - 1)) -
// 1); chi^2_2(0.95) as nu -> infinity. CHECKs nu > 1.
double Hotelling2Quantile95(double nu);

// Fills sigma_deg and radius_95_deg from the covariance and quantile.
AxisUncertainty MakeAxisUncertainty(const Eigen::Matrix<double, 3, 2>& basis,
                                    const Eigen::Matrix2d& covariance,
                                    double quantile_95);

// The squared Mahalanobis distance of the true axis from the estimate
// `axis` (either sign of either): compare with quantile_95.
double AxisMahalanobisSquared(const AxisUncertainty& uncertainty,
                              const Vec3& axis, const Vec3& true_axis);

// The angle (degrees) between two axes, sign ignored.
double AxisAngleDeg(const Vec3& a, const Vec3& b);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_SPIN_TYPES_H_
