#ifndef CISCAL_SOLVERS_POINT_UNCERTAINTY_H_
#define CISCAL_SOLVERS_POINT_UNCERTAINTY_H_

#include <Eigen/Core>

#include "ciscal/core/point_cloud.h"

namespace ciscal {

// The 0.95 quantile of the chi-square distribution with 3 degrees of freedom:
// a Gaussian 3D estimate x with covariance C lies inside
// (x - x_true)^T C^-1 (x - x_true) <= kChiSquare3Dof95 with probability 0.95.
constexpr double kChiSquare3Dof95 = 7.815;

// The first-order uncertainty of an estimated 3D point (mm).
struct PointUncertainty {
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // mm^2
  Vec3 sigma_mm = Vec3::Zero();  // sqrt of the diagonal: std per axis
  // Semi-axes of the 95% confidence ellipsoid, sqrt(7.815 lambda_i) for the
  // eigenvalues lambda_i of the covariance, ascending; the axes' directions
  // are the matching eigenvectors (columns).
  Vec3 semi_axes_95_mm = Vec3::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  bool valid = false;  // false when no covariance could be computed
};

// Fills the per-axis standard deviations and the 95% ellipsoid of a
// symmetric positive semi-definite covariance.
PointUncertainty MakePointUncertainty(const Eigen::Matrix3d& covariance);

// The squared Mahalanobis distance of `error` under the covariance; compare it
// with kChiSquare3Dof95 to test whether a point lies inside the ellipsoid.
double MahalanobisSquared(const PointUncertainty& uncertainty,
                          const Vec3& error);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_POINT_UNCERTAINTY_H_
