#ifndef CISCAL_SOLVERS_REFINE_EPILOGUE_H_
#define CISCAL_SOLVERS_REFINE_EPILOGUE_H_

#include <ceres/loss_function.h>
#include <ceres/problem.h>

#include <Eigen/Core>
#include <array>
#include <vector>

#include "ciscal/solvers/pivot_types.h"
#include "ciscal/solvers/refine_options.h"

namespace ciscal {

// What the pivot refinements (pivot_pose_refine, pivot_joint) do after the
// solve, written once.

// A rotation as Ceres' QuaternionManifold holds it, [w, x, y, z].
using CeresQuaternion = std::array<double, 4>;
CeresQuaternion ToCeresQuaternion(const Eigen::Matrix3d& rotation);
// Normalised first, as the manifold may leave it off unit length by rounding.
Eigen::Matrix3d FromCeresQuaternion(const CeresQuaternion& q);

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

// ParameterCovariance scaled by sigma^2; false when J^T J is singular or
// the covariance was not asked for.
bool ScaledCovariance(const RefineOptions& options,
                      const std::vector<const double*>& blocks, double sigma,
                      ceres::Problem* problem, Eigen::MatrixXd* covariance);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_REFINE_EPILOGUE_H_
