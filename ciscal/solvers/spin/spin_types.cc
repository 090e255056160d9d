#include "ciscal/solvers/spin/spin_types.h"

#include <glog/logging.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "ciscal/core/error.h"
#include "ciscal/core/string_util.h"

namespace ciscal {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerRad = 180.0 / kPi;

// The twist about `axis` of the rotation `q` (swing-twist decomposition), in
// (-pi, pi].
double TwistAbout(const Eigen::Matrix3d& q, const Vec3& axis) {
  const Eigen::Quaterniond quaternion(q);
  double twist = 2.0 * std::atan2(quaternion.vec().dot(axis), quaternion.w());
  if (twist > kPi) twist -= 2.0 * kPi;
  if (twist <= -kPi) twist += 2.0 * kPi;
  return twist;
}

}  // namespace

void SpinOptions::Validate() const {
  if (min_frames < 3) {
    throw InputError("spin: min_frames must be at least 3, got " +
                     std::to_string(min_frames));
  }
  if (!(min_spin_deg >= 0.0 && min_spin_deg <= 360.0)) {
    throw InputError("spin: min_spin_deg must be in [0, 360], got " +
                     StringPrintf("%g", min_spin_deg));
  }
  if (!(max_tilt_deg > 0.0 && max_tilt_deg <= 90.0)) {
    throw InputError("spin: max_tilt_deg must be in (0, 90], got " +
                     StringPrintf("%g", max_tilt_deg));
  }
}

SpinMotion MeasureSpinMotion(const std::vector<Rigid3>& poses,
                             const Vec3& axis) {
  CHECK(!poses.empty());
  CHECK_NEAR(axis.norm(), 1.0, 1e-9);
  SpinMotion motion;
  Vec3 sum = Vec3::Zero();
  for (const Rigid3& pose : poses) sum += pose.linear() * axis;
  motion.shaft_direction = sum.normalized();
  double total = 0.0, lo = 0.0, hi = 0.0, tilt2 = 0.0;
  for (size_t k = 0; k < poses.size(); ++k) {
    const Vec3 direction = poses[k].linear() * axis;
    const double tilt =
        std::atan2(direction.cross(motion.shaft_direction).norm(),
                   direction.dot(motion.shaft_direction));
    tilt2 += tilt * tilt;
    if (k == 0) continue;
    total +=
        TwistAbout(poses[k - 1].linear().transpose() * poses[k].linear(), axis);
    lo = std::min(lo, total);
    hi = std::max(hi, total);
  }
  motion.spin_range_deg = (hi - lo) * kDegPerRad;
  motion.tilt_rms_deg = std::sqrt(tilt2 / poses.size()) * kDegPerRad;
  return motion;
}

void CheckSpinFrames(const std::vector<Rigid3>& poses,
                     const SpinOptions& options) {
  if (static_cast<int>(poses.size()) < options.min_frames) {
    throw InputError("spin recording: " + std::to_string(poses.size()) +
                     " frames; expected at least " +
                     std::to_string(options.min_frames));
  }
}

void CheckSpinMotion(const SpinMotion& motion, const SpinOptions& options) {
  if (motion.tilt_rms_deg > options.max_tilt_deg) {
    throw InputError(
        "spin recording: the shaft tilted by " +
        StringPrintf("%.3g", motion.tilt_rms_deg) +
        " degrees RMS; expected a twist about the shaft with it held still "
        "(at most " +
        StringPrintf("%.3g", options.max_tilt_deg) +
        " degrees); is this a pivot recording?");
  }
  if (motion.spin_range_deg < options.min_spin_deg) {
    throw InputError("spin recording: the tool turned only " +
                     StringPrintf("%.3g", motion.spin_range_deg) +
                     " degrees about its shaft; expected at least " +
                     StringPrintf("%.3g", options.min_spin_deg) +
                     " (twist the tool further)");
  }
}

double Hotelling2Quantile95(double nu) {
  if (!(nu < 1e7)) return kChiSquare2Dof95;
  CHECK_GT(nu, 1.0) << "Hotelling quantile needs more than 1 degree of freedom";
  return nu * (std::pow(20.0, 2.0 / (nu - 1.0)) - 1.0);
}

AxisUncertainty MakeAxisUncertainty(const Eigen::Matrix<double, 3, 2>& basis,
                                    const Eigen::Matrix2d& covariance,
                                    double quantile_95) {
  AxisUncertainty u;
  u.basis = basis;
  u.covariance = covariance;
  u.quantile_95 = quantile_95;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(covariance);
  u.valid = covariance.allFinite() && eigen.eigenvalues()(0) > 0.0;
  u.sigma_deg = std::sqrt(std::max(0.0, covariance.trace())) * kDegPerRad;
  u.radius_95_deg =
      std::sqrt(quantile_95 * std::max(0.0, eigen.eigenvalues()(1))) *
      kDegPerRad;
  return u;
}

double AxisMahalanobisSquared(const AxisUncertainty& uncertainty,
                              const Vec3& axis, const Vec3& true_axis) {
  const Vec3 truth = axis.dot(true_axis) < 0.0 ? Vec3(-true_axis) : true_axis;
  // The tangent coordinates of the true axis, as a rotation of `axis`.
  const Vec3 error = axis.cross(truth);
  const double angle = std::atan2(error.norm(), axis.dot(truth));
  const Vec3 tangent = error.norm() > 0.0
                           ? Vec3(truth - axis.dot(truth) * axis).normalized()
                           : Vec3::Zero();
  const Eigen::Vector2d e = uncertainty.basis.transpose() * tangent * angle;
  return e.dot(uncertainty.covariance.ldlt().solve(e));
}

double AxisAngleDeg(const Vec3& a, const Vec3& b) {
  const double c = std::abs(a.normalized().dot(b.normalized()));
  const double s = a.normalized().cross(b.normalized()).norm();
  return std::atan2(s, c) * kDegPerRad;
}

}  // namespace ciscal
