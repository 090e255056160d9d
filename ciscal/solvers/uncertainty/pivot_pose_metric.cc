#include "ciscal/solvers/uncertainty/pivot_pose_metric.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace ciscal {

Eigen::Matrix3d EstimatePoseMetric(const std::vector<Rigid3>& poses,
                                   const Vec3& tip, const Vec3& post,
                                   const std::vector<double>& weights,
                                   const TrackerErrorModel& tracker) {
  std::vector<Vec3> residuals(poses.size());
  for (size_t k = 0; k < poses.size(); ++k) {
    residuals[k] = ToolFramePoseResidual(poses[k], tip, post);
  }
  return PoseMetricFromResiduals(residuals, tip, weights, tracker);
}

Eigen::Matrix3d PoseMetricFromResiduals(const std::vector<Vec3>& residuals,
                                        const Vec3& tip,
                                        const std::vector<double>& weights,
                                        const TrackerErrorModel& tracker) {
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  double total = 0.0;
  for (size_t k = 0; k < residuals.size(); ++k) {
    const double w = weights.empty() ? 1.0 : weights[k];
    const Vec3& v = residuals[k];
    scatter += w * v * v.transpose();
    total += w;
  }
  if (!(total >= kMinMetricFrames)) return Eigen::Matrix3d::Identity();
  Eigen::Matrix3d covariance = scatter / total;
  if (tracker.accuracy_mm > 0.0) {
    const double s2 = tracker.accuracy_mm * tracker.accuracy_mm / 3.0;
    const double l2 =
        tracker.correlation_length_mm * tracker.correlation_length_mm;
    covariance += s2 * Eigen::Matrix3d::Identity() +
                  s2 / (2.0 * l2) *
                      (tip.squaredNorm() * Eigen::Matrix3d::Identity() -
                       tip * tip.transpose());
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  Vec3 variances = eigen.eigenvalues();
  const double largest = variances.maxCoeff();
  if (!(largest > 0.0) || !std::isfinite(largest)) {
    return Eigen::Matrix3d::Identity();
  }
  const double floor = largest / (kMaxMetricAnisotropy * kMaxMetricAnisotropy);
  variances = variances.cwiseMax(floor);
  const double geometric_mean = std::cbrt(variances.prod());
  const Vec3 inverse_sigma =
      (variances / geometric_mean).cwiseSqrt().cwiseInverse();
  return inverse_sigma.asDiagonal() * eigen.eigenvectors().transpose();
}

PivotMetricNormalEquations::PivotMetricNormalEquations(
    const Eigen::Matrix3d& metric)
    : information_(metric.transpose() * metric) {}

void PivotMetricNormalEquations::Add(const Rigid3& pose, double weight) {
  if (!has_origin_) {
    origin_ = pose.translation();
    has_origin_ = true;
  }
  const Eigen::Matrix3d& rotation = pose.linear();
  const Vec3 translation = pose.translation() - origin_;
  const Eigen::Matrix3d rm = weight * rotation * information_;
  const Eigen::Matrix3d rmr = rm * rotation.transpose();
  weight_ += weight;
  sum_rotation_t_ += weight * rotation.transpose();
  sum_rotated_translation_ += weight * (rotation.transpose() * translation);
  sum_rm_ += rm;
  sum_rmr_ += rmr;
  sum_rmr_translation_ += rmr * translation;
}

bool PivotMetricNormalEquations::Solve(Vec3* tip, Vec3* post,
                                       double min_eigenvalue) const {
  if (weight_ <= 0.0) return false;
  const Eigen::Matrix3d mean_rotation_t = sum_rotation_t_ / weight_;
  const Vec3 mean_rotated_translation = sum_rotated_translation_ / weight_;
  Eigen::Matrix3d lhs = sum_rmr_ - sum_rm_ * mean_rotation_t;
  lhs = 0.5 * (lhs + lhs.transpose()).eval();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(lhs / weight_);
  if (!(eigen.eigenvalues()[0] >= min_eigenvalue)) return false;
  const Vec3 rhs = sum_rmr_translation_ - sum_rm_ * mean_rotated_translation;
  const Vec3 relative_post =
      eigen.eigenvectors() *
      (eigen.eigenvalues().cwiseInverse().asDiagonal() *
       (eigen.eigenvectors().transpose() * rhs / weight_));
  *tip = mean_rotation_t * relative_post - mean_rotated_translation;
  *post = relative_post + origin_;
  return true;
}

}  // namespace ciscal
