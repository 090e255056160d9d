#include "solvers/pivot_pose_refine.h"

#include <ceres/problem.h>

#include <algorithm>
#include <cmath>

#include "solvers/ceres_solve.h"
#include "solvers/pivot_error_terms.h"

namespace ciscal {
namespace {

// Fewer frames than this leave tip and post undetermined (two frames give
// six equations for six unknowns and no residual to estimate noise from).
constexpr int kMinKeptFrames = 3;

}  // namespace

PivotEstimate RefinePivotPoses(const std::vector<Rigid3>& poses,
                               const PivotResult& initial,
                               const RefineOptions& options) {
  options.Validate();
  std::unique_ptr<ceres::LossFunction> loss = MakeLoss(options.loss);
  const ceres::LossFunction* loss_view = loss.get();
  PivotEstimate estimate;
  estimate.pivot = initial;
  Vec3& tip = estimate.pivot.tip;
  Vec3& post = estimate.pivot.post;

  ceres::Problem problem;
  ceres::LossFunction* shared_loss = loss.release();  // owned by `problem`
  for (const Rigid3& pose : poses) {
    problem.AddResidualBlock(PivotPoseErrorTerm::Create(pose), shared_loss,
                             tip.data(), post.data());
  }
  estimate.solver = SolveProblem(options, &problem);
  ComputePivotResiduals(poses, &estimate.pivot);

  double inlier_squares = 0.0;
  int inliers = 0;
  for (size_t k = 0; k < poses.size(); ++k) {
    const double s = std::pow(estimate.pivot.frame_residuals_mm[k], 2);
    if (RobustWeight(loss_view, s) < kRejectedWeight) {
      estimate.rejected_frames.push_back(static_cast<int>(k));
    } else {
      inlier_squares += s;
      ++inliers;
    }
  }
  CheckKept(options.loss, "frames", inliers, static_cast<int>(poses.size()),
            kMinKeptFrames);
  estimate.noise_estimated = options.noise_sigma_mm <= 0.0;
  estimate.noise_sigma_mm =
      estimate.noise_estimated
          ? std::sqrt(inlier_squares / std::max(1, 3 * inliers - 6))
          : options.noise_sigma_mm;

  Eigen::MatrixXd covariance;
  if (options.compute_covariance &&
      ParameterCovariance({tip.data(), post.data()}, &problem, &covariance)) {
    covariance *= estimate.noise_sigma_mm * estimate.noise_sigma_mm;
    estimate.tip = MakePointUncertainty(covariance.topLeftCorner<3, 3>());
    estimate.post = MakePointUncertainty(covariance.bottomRightCorner<3, 3>());
  }
  return estimate;
}

}  // namespace ciscal
