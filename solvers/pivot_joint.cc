#include "solvers/pivot_joint.h"

#include <ceres/manifold.h>
#include <ceres/problem.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.h"
#include "solvers/ceres_solve.h"
#include "solvers/pivot_error_terms.h"

namespace ciscal {
namespace {

// Fewer frames than this leave the pivot undetermined.
constexpr int kMinKeptFrames = 3;

using Quaternion = std::array<double, 4>;  // [w, x, y, z], Ceres' order

Quaternion ToCeres(const Eigen::Matrix3d& rotation) {
  const Eigen::Quaterniond q(rotation);
  return {q.w(), q.x(), q.y(), q.z()};
}

Eigen::Matrix3d FromCeres(const Quaternion& q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3])
      .normalized()
      .toRotationMatrix();
}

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

}  // namespace

PivotEstimate RefinePivotJoint(const std::vector<PointCloud>& frames,
                               const ProbePoses& initial_poses,
                               const PivotResult& initial,
                               const RefineOptions& options) {
  options.Validate();
  CheckFrames(frames, initial_poses);
  const int n = initial_poses.geometry.size();
  const int num_frames = static_cast<int>(frames.size());
  // The loss on a frame's summed squared residual, scaled so that it acts on
  // the frame's mean squared marker distance (see pivot_joint.h).
  std::unique_ptr<ceres::LossFunction> loss =
      MakeLoss(ScaledLossOptions(options.loss, std::sqrt(n)));
  const ceres::LossFunction* loss_view = loss.get();

  // Gauge R_0 = I: rotate the initial probe frame by Q = R_0.
  const Eigen::Matrix3d q0 = initial_poses.poses[0].linear();
  std::vector<Quaternion> rotations;
  for (const Rigid3& pose : initial_poses.poses) {
    rotations.push_back(ToCeres(pose.linear() * q0.transpose()));
  }
  rotations[0] = {1.0, 0.0, 0.0, 0.0};
  std::vector<Vec3> relative(n);  // h_j = g_j - tip
  for (int j = 0; j < n; ++j) {
    relative[j] = q0 * (initial_poses.geometry.point(j) - initial.tip);
  }
  Vec3 post = initial.post;

  ceres::Problem problem;
  ceres::LossFunction* shared_loss = loss.release();  // owned by `problem`
  for (int k = 0; k < num_frames; ++k) {
    std::vector<double*> blocks = {rotations[k].data()};
    for (Vec3& h : relative) blocks.push_back(h.data());
    blocks.push_back(post.data());
    problem.AddResidualBlock(PivotMarkerFrameErrorTerm::Create(frames[k]),
                             shared_loss, blocks);
    problem.SetManifold(rotations[k].data(), new ceres::QuaternionManifold);
  }
  problem.SetParameterBlockConstant(rotations[0].data());

  PivotEstimate estimate;
  estimate.residual = PivotResidual::kMarkerDistance;
  estimate.solver = SolveProblem(options, &problem, ceres::DENSE_SCHUR);

  // Back to the PA1 probe frame: origin at the markers' centroid.
  Vec3 tip = Vec3::Zero();
  for (const Vec3& h : relative) tip -= h;
  tip /= n;
  Eigen::Matrix3Xd geometry(3, n);
  for (int j = 0; j < n; ++j) geometry.col(j) = relative[j] + tip;
  estimate.geometry = PointCloud(geometry);
  estimate.pivot.tip = tip;
  estimate.pivot.post = post;
  estimate.pivot.rotation_spread_deg = initial.rotation_spread_deg;

  double inlier_squares = 0.0;
  int inliers = 0;
  double all_squares = 0.0;
  for (int k = 0; k < num_frames; ++k) {
    const Eigen::Matrix3d rotation = FromCeres(rotations[k]);
    estimate.poses.push_back(MakeRigid(rotation, post - rotation * tip));
    const Eigen::Matrix3Xd error =
        frames[k].points() -
        estimate.geometry.Transformed(estimate.poses.back()).points();
    const double s = error.squaredNorm();
    const double frame_rms = std::sqrt(s / n);
    estimate.pivot.frame_residuals_mm.push_back(frame_rms);
    estimate.pivot.max_mm = std::max(estimate.pivot.max_mm, frame_rms);
    all_squares += s;
    if (RobustWeight(loss_view, s) < kRejectedWeight) {
      estimate.rejected_frames.push_back(k);
      // A rejected frame says (almost) nothing about its own rotation; a
      // redescending loss gives it a zero Jacobian, which would make J^T J
      // singular. Its rotation is a nuisance: hold it for the covariance.
      problem.SetParameterBlockConstant(rotations[k].data());
    } else {
      inlier_squares += s;
      ++inliers;
    }
  }
  estimate.pivot.rms_mm = std::sqrt(all_squares / (n * num_frames));
  CheckKept(options.loss, "frames", inliers, num_frames, kMinKeptFrames);
  estimate.noise_estimated = options.noise_sigma_mm <= 0.0;
  const int dof = 3 * n * inliers - 3 * inliers - 3 * n;
  estimate.noise_sigma_mm = estimate.noise_estimated
                                ? std::sqrt(inlier_squares / std::max(1, dof))
                                : options.noise_sigma_mm;

  // tip = -mean_j h_j, so Cov(tip) = J Cov(h) J^T with J = -[I .. I] / n.
  std::vector<const double*> blocks;
  for (const Vec3& h : relative) blocks.push_back(h.data());
  blocks.push_back(post.data());
  Eigen::MatrixXd covariance;
  if (options.compute_covariance &&
      ParameterCovariance(blocks, &problem, &covariance)) {
    covariance *= estimate.noise_sigma_mm * estimate.noise_sigma_mm;
    Eigen::MatrixXd tip_jacobian = Eigen::MatrixXd::Zero(3, 3 * n + 3);
    for (int j = 0; j < n; ++j) {
      tip_jacobian.block<3, 3>(0, 3 * j) = -Eigen::Matrix3d::Identity() / n;
    }
    estimate.tip = MakePointUncertainty(tip_jacobian * covariance *
                                        tip_jacobian.transpose());
    estimate.post = MakePointUncertainty(covariance.bottomRightCorner<3, 3>());
  }
  return estimate;
}

}  // namespace ciscal
