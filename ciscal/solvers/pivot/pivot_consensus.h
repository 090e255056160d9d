#ifndef CISCAL_SOLVERS_PIVOT_CONSENSUS_H_
#define CISCAL_SOLVERS_PIVOT_CONSENSUS_H_

#include <cstdint>
#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/optim/loss_scale.h"
#include "ciscal/solvers/pivot/pivot_algebraic.h"

namespace ciscal {

// Consensus over frames for the pose-level pivot model F_k tip = post:
// MSAC (Torr & Zisserman 2000: RANSAC scored by the truncated quadratic
// sum_k min(r_k^2, T^2), r_k = |F_k tip - post|) with local optimisation
// (LO-RANSAC, Chum, Matas & Kittler 2003: each new best model is refitted by
// least squares on its inliers until the inlier set settles).
//
// A minimal sample is 3 frames: two cannot fix the 6 unknowns, since
// R_i - R_j has rank 2 (its null space is the relative rotation's axis).
// Samples whose rotations barely differ are degenerate: the tip's error grows
// as 1 / sqrt(lambda_min) of their PivotNormalEquations::Curvature(); a
// sample is drawn again while sqrt(lambda_min) < sin(min_sample_rotation_deg
// / 2), the value of two frames that far apart about perpendicular axes.
//
// The inlier radius T is given, or found from the data: the first
// SamplesNeeded(0.5) samples are scored by the median of r_k^2 (least median
// of squares, which needs half the frames to be inliers), and the best one's
// residuals give the noise level (EstimatePoseNoise) and T, its 95% radius;
// local optimisation then re-estimates both from its refits. The search stops
// after SamplesNeeded(w) samples, w the best model's inlier fraction: N = log(1
// - confidence) / log(1 - w^3), bounded by min_samples and max_samples.
// Deterministic for a given seed (std::mt19937_64, whose output the C++
// standard fixes; indices drawn by rejection, no implementation-defined
// distribution).
struct ConsensusOptions {
  uint64_t seed = 1;
  double confidence = 0.999;
  int min_samples = 10;
  int max_samples = 1000;
  double threshold_mm = 0.0;  // inlier radius T; 0 finds it from the data
  // From the data, T is the radius holding this fraction of the inliers.
  double inlier_quantile = 0.999;
  double min_sample_rotation_deg = 10.0;
  int max_local_iterations = 10;

  // Throws InputError naming the first option out of range.
  void Validate() const;
};

// The inlier noise of the pose model's residuals e_k = F_k tip - post. A
// tracker's rotation jitter, seen through the lever from the markers to the
// tip, moves the tip perpendicular to the tool's axis, so e_k is nearly
// two-dimensional in the tool frame (effective dof 2.2 on the shared real
// recording, 2.0-2.3 on synthetic marker recordings), not three: assuming 3
// puts the 95% radius at the inliers' 85% quantile. So the dof is
// EffectiveDof of the covariance of R_k^T e_k over the frames inside the
// current radius (`previous`, or the better half of the frames), then
// EstimateNoiseScale with it, alternating until the dof settles. sigma is
// then divided by sqrt(1 - 2 / K) for the K frames inside the radius: a fit
// of 6 parameters to 3K equations leaves residuals that much smaller than the
// errors, which matters with few frames. With a tool-frame `metric` S
// (ciscal/solvers/uncertainty/pivot_pose_metric.h) the residuals are S R_k^T
// e_k instead.
NoiseScale EstimatePoseNoise(
    const std::vector<Rigid3>& poses, const Vec3& tip, const Vec3& post,
    const NoiseScale* previous = nullptr,
    const Eigen::Matrix3d& metric = Eigen::Matrix3d::Identity());

// The number of 3-frame samples that contain one all-inlier sample with
// probability `confidence` when a fraction `inlier_fraction` of frames are
// inliers, not bounded.
int SamplesNeeded(double inlier_fraction, double confidence);

struct ConsensusResult {
  // Least squares on the inliers; residuals of every frame.
  PivotResult pivot;
  std::vector<bool> inliers;  // r_k <= threshold_mm
  int num_inliers = 0;
  double inlier_fraction = 0.0;
  double threshold_mm = 0.0;        // the inlier radius T at the end
  bool threshold_from_data = true;  // false when given
  // The inlier noise estimated from the final model's residuals
  // (T = noise.radius_mm when found from the data).
  NoiseScale noise;
  int samples = 0;             // hypotheses scored
  int degenerate_samples = 0;  // drawn and refused (too little rotation)
  int local_optimisations = 0;
  uint64_t seed = 0;
};

// Throws InputError on bad options, fewer than 3 frames, when no
// non-degenerate sample can be drawn (too little rotation) or when no model
// has 3 inliers. Does not check the recording's rotation spread
// (CheckPivotPoses does).
ConsensusResult PivotConsensus(const std::vector<Rigid3>& poses,
                               const ConsensusOptions& options = {});

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_PIVOT_CONSENSUS_H_
