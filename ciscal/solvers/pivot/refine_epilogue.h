#ifndef CISCAL_SOLVERS_REFINE_EPILOGUE_H_
#define CISCAL_SOLVERS_REFINE_EPILOGUE_H_

#include <ceres/loss_function.h>
#include <ceres/problem.h>

#include <Eigen/Core>
#include <vector>

#include "ciscal/solvers/optim/ceres_solve.h"
#include "ciscal/solvers/optim/refine_options.h"
#include "ciscal/solvers/pivot/pivot_types.h"

namespace ciscal {

// What the pivot refinements (pivot_pose_refine, pivot_joint) do after the
// solve, written once.

// The residual blocks whose RobustWeight at the solution is below
// kRejectedWeight (ascending), and the summed squared norms of the others.
struct BlockRejection {
  std::vector<int> rejected;
  double kept_sum_squares = 0.0;
  int kept = 0;
};
BlockRejection RejectBlocks(const ceres::LossFunction* loss,
                            const std::vector<double>& squared_norms);

// CheckKept (InputError when fewer than `min_kept` frames are left), then
// the rejected frames and the noise sigma into `estimate`: given by
// options.noise_sigma_mm, or sqrt(kept_sum_squares / max(1, dof)).
void FinishRefinement(const RefineOptions& options,
                      const BlockRejection& rejection, int min_kept, int dof,
                      PivotEstimate* estimate);

// The covariance of `blocks`, every variable block of the problem (as
// SchurMarginalCovariance with no frame blocks: (J^T J)^-1, loss applied),
// scaled by sigma^2; false when J^T J is singular or the covariance was not
// asked for.
bool ScaledCovariance(const RefineOptions& options,
                      const std::vector<const double*>& blocks, double sigma,
                      ceres::Problem* problem, Eigen::MatrixXd* covariance);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_REFINE_EPILOGUE_H_
