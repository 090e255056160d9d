#include "ciscal/solvers/registration/point_uncertainty.h"

#include <glog/logging.h>

#include <Eigen/Eigenvalues>
#include <cmath>

namespace ciscal {

PointUncertainty MakePointUncertainty(const Eigen::Matrix3d& covariance) {
  CHECK(covariance.allFinite()) << "covariance is not finite";
  PointUncertainty result;
  result.covariance = 0.5 * (covariance + covariance.transpose());
  result.sigma_mm = result.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(result.covariance);
  result.semi_axes_95_mm =
      (kChiSquare3Dof95 * eigen.eigenvalues().cwiseMax(0.0)).cwiseSqrt();
  result.axes = eigen.eigenvectors();
  result.valid = true;
  return result;
}

double MahalanobisSquared(const PointUncertainty& uncertainty,
                          const Vec3& error) {
  CHECK(uncertainty.valid) << "no covariance to measure against";
  return error.dot(uncertainty.covariance.ldlt().solve(error));
}

}  // namespace ciscal
