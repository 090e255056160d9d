#include "ciscal/solvers/pivot_joint.h"

#include <ceres/manifold.h>
#include <ceres/problem.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

#include "ciscal/core/error.h"
#include "ciscal/solvers/ceres_solve.h"
#include "ciscal/solvers/pivot_error_terms.h"
#include "ciscal/solvers/refine_epilogue.h"
#include "ciscal/solvers/schur_covariance.h"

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

// The unknowns of the joint problem in the gauge R_0 = I. The problem keeps
// pointers into them, so they stay in place once it is built.
struct JointParameters {
  std::vector<CeresQuaternion> rotations;
  std::vector<Vec3> relative;  // h_j = g_j - tip
  Vec3 post = Vec3::Zero();
};

// Stage 1: the start in the gauge (rotate the initial probe frame by
// Q = R_0) and the problem, one residual block per frame on the shared
// `loss` (owned by the problem).
void BuildJointProblem(const std::vector<PointCloud>& frames,
                       const ProbePoses& initial_poses,
                       const PivotResult& initial, ceres::LossFunction* loss,
                       JointParameters* p, ceres::Problem* problem) {
  const int n = initial_poses.geometry.size();
  const Eigen::Matrix3d q0 = initial_poses.poses[0].linear();
  for (const Rigid3& pose : initial_poses.poses) {
    p->rotations.push_back(ToCeresQuaternion(pose.linear() * q0.transpose()));
  }
  p->rotations[0] = {1.0, 0.0, 0.0, 0.0};
  p->relative.resize(n);
  for (int j = 0; j < n; ++j) {
    p->relative[j] = q0 * (initial_poses.geometry.point(j) - initial.tip);
  }
  p->post = initial.post;
  for (size_t k = 0; k < frames.size(); ++k) {
    std::vector<double*> blocks = {p->rotations[k].data()};
    for (Vec3& h : p->relative) blocks.push_back(h.data());
    blocks.push_back(p->post.data());
    problem->AddResidualBlock(PivotMarkerFrameErrorTerm::Create(frames[k]),
                              loss, blocks);
    problem->SetManifold(p->rotations[k].data(), new ceres::QuaternionManifold);
  }
  problem->SetParameterBlockConstant(p->rotations[0].data());
}

// Stage 3: back to the PA1 probe frame (origin at the markers' centroid),
// the per-frame residuals, the rejection and the noise level; the rejected
// frames' rotations are held for the covariance.
void JointEpilogue(const std::vector<PointCloud>& frames,
                   const ceres::LossFunction* loss,
                   const RefineOptions& options, const JointParameters& p,
                   ceres::Problem* problem, PivotEstimate* estimate) {
  const int n = static_cast<int>(p.relative.size());
  const int num_frames = static_cast<int>(frames.size());
  Vec3 tip = Vec3::Zero();
  for (const Vec3& h : p.relative) tip -= h;
  tip /= n;
  Eigen::Matrix3Xd geometry(3, n);
  for (int j = 0; j < n; ++j) geometry.col(j) = p.relative[j] + tip;
  estimate->geometry = PointCloud(geometry);
  estimate->pivot.tip = tip;
  estimate->pivot.post = p.post;

  double all_squares = 0.0;
  std::vector<double> squared_norms;
  for (int k = 0; k < num_frames; ++k) {
    const Eigen::Matrix3d rotation = FromCeresQuaternion(p.rotations[k]);
    estimate->poses.push_back(MakeRigid(rotation, p.post - rotation * tip));
    const Eigen::Matrix3Xd error =
        frames[k].points() -
        estimate->geometry.Transformed(estimate->poses.back()).points();
    const double s = error.squaredNorm();
    const double frame_rms = std::sqrt(s / n);
    estimate->pivot.frame_residuals_mm.push_back(frame_rms);
    estimate->pivot.max_mm = std::max(estimate->pivot.max_mm, frame_rms);
    all_squares += s;
    squared_norms.push_back(s);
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
// and post. tip = -mean_j h_j, so Cov(tip) = J Cov(h) J^T with
// J = -[I .. I] / n. (A Schur-complement covariance can replace this stage.)
void JointCovariance(const RefineOptions& options, const JointParameters& p,
                     ceres::Problem* problem, PivotEstimate* estimate) {
  const int n = static_cast<int>(p.relative.size());
  std::vector<const double*> blocks;
  for (const Vec3& h : p.relative) blocks.push_back(h.data());
  blocks.push_back(p.post.data());
  // The Schur complement of the per-frame rotations: linear in the frames,
  // where ceres::Covariance's dense SVD over every rotation was cubic.
  Eigen::MatrixXd covariance;
  if (!options.compute_covariance ||
      !SchurMarginalCovariance(problem, blocks, &covariance)) {
    return;
  }
  covariance *= estimate->noise_sigma_mm * estimate->noise_sigma_mm;
  Eigen::MatrixXd tip_jacobian = Eigen::MatrixXd::Zero(3, 3 * n + 3);
  for (int j = 0; j < n; ++j) {
    tip_jacobian.block<3, 3>(0, 3 * j) = -Eigen::Matrix3d::Identity() / n;
  }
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
  ceres::Problem problem;
  BuildJointProblem(frames, initial_poses, initial,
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

}  // namespace ciscal
