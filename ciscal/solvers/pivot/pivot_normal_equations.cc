#include "ciscal/solvers/pivot/pivot_normal_equations.h"

#include <Eigen/Eigenvalues>

namespace ciscal {

void PivotNormalEquations::Add(const Rigid3& pose, double weight) {
  if (!has_origin_) {
    origin_ = pose.translation();
    has_origin_ = true;
  }
  const Vec3 translation = pose.translation() - origin_;
  weight_ += weight;
  sum_rotation_ += weight * pose.linear();
  sum_translation_ += weight * translation;
  sum_rotated_translation_ +=
      weight * (pose.linear().transpose() * translation);
}

Eigen::Matrix3d PivotNormalEquations::Curvature() const {
  if (weight_ <= 0.0) return Eigen::Matrix3d::Zero();
  const Eigen::Matrix3d mean_rotation = sum_rotation_ / weight_;
  return Eigen::Matrix3d::Identity() -
         mean_rotation.transpose() * mean_rotation;
}

bool PivotNormalEquations::Solve(Vec3* tip, Vec3* post,
                                 double min_eigenvalue) const {
  if (weight_ <= 0.0) return false;
  const Eigen::Matrix3d mean_rotation = sum_rotation_ / weight_;
  const Vec3 mean_translation = sum_translation_ / weight_;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(Curvature());
  if (!(eigen.eigenvalues()[0] >= min_eigenvalue)) return false;
  const Vec3 rhs = mean_rotation.transpose() * mean_translation -
                   sum_rotated_translation_ / weight_;
  *tip =
      eigen.eigenvectors() * (eigen.eigenvalues().cwiseInverse().asDiagonal() *
                              (eigen.eigenvectors().transpose() * rhs));
  *post = mean_rotation * *tip + mean_translation + origin_;
  return true;
}

}  // namespace ciscal
