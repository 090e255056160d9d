#include "ciscal/solvers/pivot/refine_epilogue.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "ciscal/solvers/optim/ceres_solve.h"
#include "ciscal/solvers/optim/robust_loss.h"
#include "ciscal/solvers/optim/schur_covariance.h"

namespace ciscal {

BlockRejection RejectBlocks(const ceres::LossFunction* loss,
                            const std::vector<double>& squared_norms) {
  BlockRejection rejection;
  for (size_t k = 0; k < squared_norms.size(); ++k) {
    if (RobustWeight(loss, squared_norms[k]) < kRejectedWeight) {
      rejection.rejected.push_back(static_cast<int>(k));
    } else {
      rejection.kept_sum_squares += squared_norms[k];
      ++rejection.kept;
    }
  }
  return rejection;
}

void FinishRefinement(const RefineOptions& options,
                      const BlockRejection& rejection, int min_kept, int dof,
                      PivotEstimate* estimate) {
  const int total =
      rejection.kept + static_cast<int>(rejection.rejected.size());
  CheckKept(options.loss, "frames", rejection.kept, total, min_kept);
  estimate->rejected_frames = rejection.rejected;
  estimate->noise_estimated = options.noise_sigma_mm <= 0.0;
  estimate->noise_sigma_mm =
      estimate->noise_estimated
          ? std::sqrt(rejection.kept_sum_squares / std::max(1, dof))
          : options.noise_sigma_mm;
}

bool ScaledCovariance(const RefineOptions& options,
                      const std::vector<const double*>& blocks, double sigma,
                      ceres::Problem* problem, Eigen::MatrixXd* covariance) {
  // (J^T J)^-1 summed block by block: ceres::Covariance's sparse QR of J
  // took 1.7 KB a frame (10^6 frames of the pose model: 1.7 GB).
  if (!options.compute_covariance ||
      !SchurMarginalCovariance(problem, blocks, covariance)) {
    return false;
  }
  *covariance *= sigma * sigma;
  return true;
}

}  // namespace ciscal
