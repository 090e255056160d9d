#include "ciscal/solvers/uncertainty/pivot_algebraic_uncertainty.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace ciscal {

PivotEstimate AlgebraicPivotUncertainty(const std::vector<Rigid3>& poses,
                                        const PivotResult& algebraic,
                                        double noise_sigma_mm) {
  const int n = static_cast<int>(poses.size());
  CHECK_EQ(static_cast<int>(algebraic.frame_residuals_mm.size()), n)
      << "the algebraic result does not belong to these poses";
  PivotEstimate estimate;
  estimate.pivot = algebraic;
  // A^T A for A = [R_k  -I] stacked: [[K I, -sum R_k^T], [-sum R_k, K I]].
  Eigen::Matrix3d rotation_sum = Eigen::Matrix3d::Zero();
  for (const Rigid3& pose : poses) rotation_sum += pose.linear();
  Eigen::Matrix<double, 6, 6> normal;
  normal << n * Eigen::Matrix3d::Identity(), -rotation_sum.transpose(),
      -rotation_sum, n * Eigen::Matrix3d::Identity();
  // |A x - b|^2 is the sum of the squared frame residuals.
  const double sum_squares =
      algebraic.rms_mm * algebraic.rms_mm * static_cast<double>(n);
  estimate.noise_estimated = noise_sigma_mm <= 0.0;
  estimate.noise_sigma_mm =
      estimate.noise_estimated ? std::sqrt(sum_squares / std::max(1, 3 * n - 6))
                               : noise_sigma_mm;
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(normal);
  const Eigen::Matrix<double, 6, 6> covariance =
      estimate.noise_sigma_mm * estimate.noise_sigma_mm *
      ldlt.solve(Eigen::Matrix<double, 6, 6>::Identity());
  if (ldlt.info() == Eigen::Success && covariance.allFinite()) {
    estimate.tip = MakePointUncertainty(covariance.topLeftCorner<3, 3>());
    estimate.post = MakePointUncertainty(covariance.bottomRightCorner<3, 3>());
  }
  estimate.solver.usable = true;
  return estimate;
}

}  // namespace ciscal
