#include "ciscal/solvers/estimators/pivot_joint.h"

#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <glog/logging.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

#include "ciscal/core/error.h"
#include "ciscal/solvers/optim/ceres_solve.h"
#include "ciscal/solvers/optim/schur_covariance.h"
#include "ciscal/solvers/pivot/pivot_error_terms.h"
#include "ciscal/solvers/pivot/refine_epilogue.h"
#include "ciscal/solvers/uncertainty/tool_frame.h"

namespace ciscal {
namespace {

// Fewer frames than this leave the pivot undetermined.
constexpr int kMinKeptFrames = 3;

void CheckFrames(const std::vector<PointCloud>& frames,
                 const ProbePoses& initial_poses) {
  if (frames.size() != initial_poses.poses.size()) {
    throw InputError(
        "joint pivot calibration: " + std::to_string(frames.size()) +
        " frames but " + std::to_string(initial_poses.poses.size()) +
        " initial poses");
  }
  const int n = initial_poses.geometry.size();
  if (n < 3) {
    throw InputError("joint pivot calibration needs at least 3 markers, got " +
                     std::to_string(n));
  }
  for (size_t k = 0; k < frames.size(); ++k) {
    if (frames[k].size() != n) {
      throw InputError("joint pivot calibration: frame " + std::to_string(k) +
                       " has " + std::to_string(frames[k].size()) +
                       " markers, the probe " + std::to_string(n));
    }
  }
}

// The unknowns of the joint problem in the gauge R_0 = I, frame k on post
// post_of_frame[k] (all on post 0 when empty). The problem keeps pointers
// into them, so they stay in place once it is built.
struct JointParameters {
  std::vector<CeresQuaternion> rotations;
  std::vector<Vec3> relative;  // h_j = g_j - tip
  std::vector<Vec3> posts;
  std::vector<int> post_of_frame;

  int PostOf(size_t k) const {
    return post_of_frame.empty() ? 0 : post_of_frame[k];
  }
};

// Stage 1: the start in the gauge (rotate the initial probe frame by
// Q = R_0) and the problem, one residual block per frame on the shared
// `loss` (owned by the problem); p->posts and p->post_of_frame are set.
void BuildJointProblem(const std::vector<PointCloud>& frames,
                       const ProbePoses& initial_poses, const Vec3& tip,
                       ceres::LossFunction* loss, JointParameters* p,
                       ceres::Problem* problem) {
  const int n = initial_poses.geometry.size();
  const Eigen::Matrix3d q0 = initial_poses.poses[0].linear();
  for (const Rigid3& pose : initial_poses.poses) {
    p->rotations.push_back(ToCeresQuaternion(pose.linear() * q0.transpose()));
  }
  p->rotations[0] = {1.0, 0.0, 0.0, 0.0};
  p->relative.resize(n);
  for (int j = 0; j < n; ++j) {
    p->relative[j] = q0 * (initial_poses.geometry.point(j) - tip);
  }
  for (size_t k = 0; k < frames.size(); ++k) {
    std::vector<double*> blocks = {p->rotations[k].data()};
    for (Vec3& h : p->relative) blocks.push_back(h.data());
    blocks.push_back(p->posts[p->PostOf(k)].data());
    problem->AddResidualBlock(PivotMarkerFrameErrorTerm::Create(frames[k]),
                              loss, blocks);
    problem->SetManifold(p->rotations[k].data(), new ceres::QuaternionManifold);
  }
  problem->SetParameterBlockConstant(p->rotations[0].data());
}

// Back to the PA1 probe frame (origin at the markers' centroid): the
// geometry, tip and per-frame poses, and each frame's summed squared marker
// residual.
JointPostsFit ToProbeFrame(const std::vector<PointCloud>& frames,
                           const JointParameters& p) {
  const int n = static_cast<int>(p.relative.size());
  JointPostsFit fit;
  for (const Vec3& h : p.relative) fit.tip -= h;
  fit.tip /= n;
  Eigen::Matrix3Xd geometry(3, n);
  for (int j = 0; j < n; ++j) geometry.col(j) = p.relative[j] + fit.tip;
  fit.geometry = PointCloud(geometry);
  fit.posts = p.posts;
  for (size_t k = 0; k < frames.size(); ++k) {
    const Eigen::Matrix3d rotation = FromCeresQuaternion(p.rotations[k]);
    fit.poses.push_back(
        MakeRigid(rotation, p.posts[p.PostOf(k)] - rotation * fit.tip));
    fit.squared_norms.push_back(
        (frames[k].points() -
         fit.geometry.Transformed(fit.poses.back()).points())
            .squaredNorm());
  }
  return fit;
}

// Stage 3: back to the probe frame, the per-frame residuals, the rejection
// and the noise level; the rejected frames' rotations are held for the
// covariance.
void JointEpilogue(const std::vector<PointCloud>& frames,
                   const ceres::LossFunction* loss,
                   const RefineOptions& options, const JointParameters& p,
                   ceres::Problem* problem, PivotEstimate* estimate) {
  const int n = static_cast<int>(p.relative.size());
  const int num_frames = static_cast<int>(frames.size());
  JointPostsFit fit = ToProbeFrame(frames, p);
  estimate->geometry = std::move(fit.geometry);
  estimate->pivot.tip = fit.tip;
  estimate->pivot.post = p.posts[0];
  estimate->poses = std::move(fit.poses);

  double all_squares = 0.0;
  const std::vector<double>& squared_norms = fit.squared_norms;
  for (double s : squared_norms) {
    const double frame_rms = std::sqrt(s / n);
    estimate->pivot.frame_residuals_mm.push_back(frame_rms);
    estimate->pivot.max_mm = std::max(estimate->pivot.max_mm, frame_rms);
    all_squares += s;
  }
  estimate->pivot.rms_mm = std::sqrt(all_squares / (n * num_frames));
  const BlockRejection rejection = RejectBlocks(loss, squared_norms);
  // A rejected frame says (almost) nothing about its own rotation; a
  // redescending loss gives it a zero Jacobian, which would make J^T J
  // singular. Its rotation is a nuisance: hold it for the covariance.
  for (int k : rejection.rejected) {
    problem->SetParameterBlockConstant(p.rotations[k].data());
  }
  const int kept = rejection.kept;
  FinishRefinement(options, rejection, kMinKeptFrames,
                   3 * n * kept - 3 * kept - 3 * n, estimate);
}

// Stage 4: the covariances of tip and post from ceres::Covariance over h_j
// and post: Cov(tip) = J Cov(h) J^T, J the tip's Jacobian relative to the
// markers (tip = -mean_j h_j in the gauge's axes, less the gauge's turn).
void JointCovariance(const RefineOptions& options, const JointParameters& p,
                     ceres::Problem* problem, PivotEstimate* estimate) {
  const int n = static_cast<int>(p.relative.size());
  std::vector<const double*> blocks;
  for (const Vec3& h : p.relative) blocks.push_back(h.data());
  blocks.push_back(p.posts[0].data());
  // The Schur complement of the per-frame rotations: linear in the frames,
  // where ceres::Covariance's dense SVD over every rotation was cubic.
  Eigen::MatrixXd covariance;
  if (!options.compute_covariance ||
      !SchurMarginalCovariance(problem, blocks, &covariance)) {
    return;
  }
  covariance *= estimate->noise_sigma_mm * estimate->noise_sigma_mm;
  // The tip relative to the markers (tool_frame.h), free of the gauge.
  Eigen::MatrixXd tip_jacobian = Eigen::MatrixXd::Zero(3, 3 * n + 3);
  tip_jacobian.leftCols(3 * n) = TipInToolFrameJacobian(
      estimate->geometry, estimate->pivot.tip, Eigen::Matrix3d::Identity());
  estimate->tip = MakePointUncertainty(tip_jacobian * covariance *
                                       tip_jacobian.transpose());
  estimate->post = MakePointUncertainty(covariance.bottomRightCorner<3, 3>());
}

}  // namespace

PivotEstimate RefinePivotJoint(const std::vector<PointCloud>& frames,
                               const ProbePoses& initial_poses,
                               const PivotResult& initial,
                               const RefineOptions& options) {
  options.Validate();
  CheckFrames(frames, initial_poses);
  const int n = initial_poses.geometry.size();
  // The loss on a frame's summed squared residual, scaled so that it acts on
  // the frame's mean squared marker distance (see pivot_joint.h).
  std::unique_ptr<ceres::LossFunction> loss =
      MakeLoss(ScaledLossOptions(options.loss, std::sqrt(n)));
  const ceres::LossFunction* loss_view = loss.get();

  JointParameters parameters;
  parameters.posts = {initial.post};
  ceres::Problem problem;
  BuildJointProblem(frames, initial_poses, initial.tip,
                    loss.release() /* owned by `problem` */, &parameters,
                    &problem);

  PivotEstimate estimate;
  estimate.residual = PivotResidual::kMarkerDistance;
  estimate.pivot.rotation_spread_deg = initial.rotation_spread_deg;
  estimate.solver = SolveProblem(options, &problem, ceres::DENSE_SCHUR);
  JointEpilogue(frames, loss_view, options, parameters, &problem, &estimate);
  JointCovariance(options, parameters, &problem, &estimate);
  return estimate;
}

JointPostsFit RefineJointPosts(const std::vector<PointCloud>& frames,
                               const std::vector<int>& post_of_frame,
                               const ProbePoses& initial_poses, const Vec3& tip,
                               const std::vector<Vec3>& posts,
                               const RefineOptions& options) {
  options.Validate();
  CheckFrames(frames, initial_poses);
  CHECK_EQ(post_of_frame.size(), frames.size());
  const int n = initial_poses.geometry.size();
  JointParameters parameters;
  parameters.posts = posts;
  parameters.post_of_frame = post_of_frame;
  ceres::Problem problem;
  BuildJointProblem(frames, initial_poses, tip,
                    MakeLoss(ScaledLossOptions(options.loss, std::sqrt(n)))
                        .release() /* owned by `problem` */,
                    &parameters, &problem);
  const SolverStats solver =
      SolveProblem(options, &problem, ceres::DENSE_SCHUR);
  JointPostsFit fit = ToProbeFrame(frames, parameters);
  fit.solver = solver;
  return fit;
}

}  // namespace ciscal
