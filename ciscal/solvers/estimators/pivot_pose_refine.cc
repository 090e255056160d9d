#include "ciscal/solvers/estimators/pivot_pose_refine.h"

#include <ceres/problem.h>

#include <algorithm>
#include <cmath>
#include <deque>

#include "ciscal/solvers/optim/ceres_solve.h"
#include "ciscal/solvers/pivot/pivot_algebraic.h"
#include "ciscal/solvers/pivot/pivot_error_terms.h"
#include "ciscal/solvers/pivot/refine_epilogue.h"
#include "ciscal/solvers/uncertainty/pivot_pose_metric.h"

namespace ciscal {
namespace {

// Fewer frames than this leave tip and post undetermined (two frames give
// six equations for six unknowns and no residual to estimate noise from).
constexpr int kMinKeptFrames = 3;

}  // namespace

PivotEstimate RefinePivotPoses(const std::vector<Rigid3>& poses,
                               const PivotResult& initial,
                               const RefineOptions& options,
                               const Eigen::Matrix3d& metric) {
  options.Validate();
  const std::unique_ptr<ceres::LossFunction> loss = MakeLoss(options.loss);
  const ceres::LossFunction* loss_view = loss.get();
  PivotEstimate estimate;
  estimate.pivot = initial;
  estimate.pose_metric = metric;
  Vec3& tip = estimate.pivot.tip;
  Vec3& post = estimate.pivot.post;

  // The residuals and the loss outlive `problem`, which does not own them:
  // no allocation and ownership count per block.
  std::deque<PivotPoseErrorTerm::Cost> costs;
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  for (const Rigid3& pose : poses) {
    costs.emplace_back(PivotPoseErrorTerm(pose, metric));
    problem.AddResidualBlock(&costs.back(), loss.get(), tip.data(),
                             post.data());
  }
  // Six unknowns: the normal equations, not a QR of the dense 3K x 6
  // Jacobian's copy (144 bytes a frame).
  estimate.solver =
      SolveProblem(options, &problem, ceres::DENSE_NORMAL_CHOLESKY);
  ComputePivotResiduals(poses, &estimate.pivot);

  std::vector<double> squared_norms;
  const bool isotropic = metric.isIdentity(0.0);
  for (size_t k = 0; k < poses.size(); ++k) {
    squared_norms.push_back(
        isotropic
            ? std::pow(estimate.pivot.frame_residuals_mm[k], 2)
            : WhitenedPoseResidual(poses[k], tip, post, metric).squaredNorm());
  }
  const BlockRejection rejection = RejectBlocks(loss_view, squared_norms);
  FinishRefinement(options, rejection, kMinKeptFrames, 3 * rejection.kept - 6,
                   &estimate);

  Eigen::MatrixXd covariance;
  if (ScaledCovariance(options, {tip.data(), post.data()},
                       estimate.noise_sigma_mm, &problem, &covariance)) {
    estimate.tip = MakePointUncertainty(covariance.topLeftCorner<3, 3>());
    estimate.post = MakePointUncertainty(covariance.bottomRightCorner<3, 3>());
  }
  return estimate;
}

}  // namespace ciscal
