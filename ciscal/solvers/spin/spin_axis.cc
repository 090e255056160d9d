#include "ciscal/solvers/spin/spin_axis.h"

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace ciscal {
namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

// Two unit vectors completing `v` (unit) to an orthonormal basis.
Eigen::Matrix<double, 3, 2> TangentBasis(const Vec3& v) {
  Eigen::Matrix<double, 3, 2> basis;
  basis.col(0) = v.unitOrthogonal();
  basis.col(1) = v.cross(basis.col(0));
  return basis;
}

}  // namespace

SpinAxisEstimate EstimateSpinAxis(const std::vector<Rigid3>& poses,
                                  const SpinAxisOptions& options) {
  options.spin.Validate();
  CheckSpinFrames(poses, options.spin);
  const int num_frames = static_cast<int>(poses.size());
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (const Rigid3& pose : poses) sum += pose.linear();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(
      sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
  SpinAxisEstimate out;
  out.num_frames = num_frames;
  out.axis = svd.matrixV().col(0).normalized();
  out.shaft_direction = svd.matrixU().col(0).normalized();
  out.motion = MeasureSpinMotion(poses, out.axis);
  CheckSpinMotion(out.motion, options.spin);

  const Eigen::Matrix<double, 3, 2> b = TangentBasis(out.axis);
  const Eigen::Matrix<double, 3, 2> c = TangentBasis(out.shaft_direction);
  using Matrix34 = Eigen::Matrix<double, 3, 4>;
  using Matrix4 = Eigen::Matrix4d;
  std::vector<Matrix34> jacobians(num_frames);
  std::vector<Vec3> residuals(num_frames);
  Matrix4 h = Matrix4::Zero();
  double squared = 0.0, angle2 = 0.0;
  for (int k = 0; k < num_frames; ++k) {
    const Eigen::Matrix3d rotation = poses[k].linear();
    const Vec3 direction = rotation * out.axis;
    residuals[k] = direction - out.shaft_direction;
    jacobians[k] << rotation * b, -c;
    h += jacobians[k].transpose() * jacobians[k];
    squared += residuals[k].squaredNorm();
    const double angle = std::atan2(direction.cross(out.shaft_direction).norm(),
                                    direction.dot(out.shaft_direction));
    angle2 += angle * angle;
  }
  out.residual_rms_deg = std::sqrt(angle2 / num_frames) * kDegPerRad;
  const Matrix4 h_inverse = h.ldlt().solve(Matrix4::Identity());
  const double sigma2 = squared / (2.0 * num_frames - 4.0);
  out.independent = MakeAxisUncertainty(
      b, sigma2 * h_inverse.topLeftCorner<2, 2>(), kChiSquare2Dof95);

  // Influences psi_k and the leverage of the axis block (see
  // ciscal/solvers/uncertainty/pivot_correlated_covariance.h).
  Eigen::MatrixXd influence(4, num_frames);
  Matrix4 leverage_sum = Matrix4::Zero();
  for (int k = 0; k < num_frames; ++k) {
    influence.col(k) = h_inverse * (jacobians[k].transpose() * residuals[k]);
    const Matrix4 hk = jacobians[k].transpose() * jacobians[k];
    leverage_sum += hk * h_inverse * hk;
  }
  const Matrix4 spread = h_inverse * leverage_sum * h_inverse;
  const double leverage = spread.topLeftCorner<2, 2>().trace() /
                          h_inverse.topLeftCorner<2, 2>().trace();
  const LongRunCovariance long_run = EstimateLongRunCovariance(
      influence, leverage, {0, 1}, options.correlated);
  out.bandwidth_frames = long_run.bandwidth;
  out.lag1_autocorrelation = long_run.lag1_autocorrelation;
  const Eigen::Matrix2d axis_covariance =
      long_run.covariance.topLeftCorner<2, 2>();
  out.effective_frames = std::clamp(
      num_frames * long_run.covariance_iid.topLeftCorner<2, 2>().trace() /
          axis_covariance.trace(),
      1.0, static_cast<double>(num_frames));
  // nu = min(K - 2, ...) can be 1 on 3 frames, where the region is
  // unbounded; 1.5 keeps the quantile finite (and huge).
  out.correlated = MakeAxisUncertainty(
      b, axis_covariance,
      Hotelling2Quantile95(std::max(1.5, long_run.degrees_of_freedom)));
  out.headline_correlated =
      out.correlated.valid &&
      out.correlated.radius_95_deg > out.independent.radius_95_deg;
  out.headline = out.headline_correlated ? out.correlated : out.independent;
  return out;
}

}  // namespace ciscal
