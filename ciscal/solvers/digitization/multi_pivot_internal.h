#ifndef CISCAL_SOLVERS_MULTI_PIVOT_INTERNAL_H_
#define CISCAL_SOLVERS_MULTI_PIVOT_INTERNAL_H_

#include <ceres/loss_function.h>

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/digitization/multi_pivot.h"
#include "ciscal/solvers/uncertainty/pivot_pose_metric.h"
#include "ciscal/solvers/uncertainty/pivot_sandwich_internal.h"

// What the pose and the marker model of landmark digitizing share
// (ciscal/solvers/digitization/multi_pivot.cc,
// ciscal/solvers/digitization/multi_pivot_markers.cc).
namespace ciscal {

struct MultiPivotSolution {
  Vec3 tip = Vec3::Zero();
  std::vector<Vec3> posts;
};

// The used frames and their posts; the blocks are [tip; q_1..q_P] (no tip
// block when it is known).
struct MultiPivotProblem {
  const std::vector<Rigid3>* poses;
  std::vector<int> frames;  // used, ascending
  std::vector<int> post;    // post of frames[i]
  int num_posts = 0;
  bool free_tip = true;

  int Size() const { return (free_tip ? 3 : 0) + 3 * num_posts; }
  int PostOffset(int e) const { return (free_tip ? 3 : 0) + 3 * e; }
  const Rigid3& Pose(int i) const { return (*poses)[frames[i]]; }

  // S R^T (F tip - q) of used frame i.
  Vec3 Residual(int i, const MultiPivotSolution& x,
                const Eigen::Matrix3d& s) const {
    return WhitenedPoseResidual(Pose(i), x.tip, x.posts[post[i]], s);
  }

  // The poses moved by -q_e(k), so that every post is the origin: the
  // single-post functions of the pose model then apply unchanged.
  std::vector<Rigid3> Shifted(const MultiPivotSolution& x) const {
    std::vector<Rigid3> shifted;
    shifted.reserve(frames.size());
    for (size_t i = 0; i < frames.size(); ++i) {
      Rigid3 pose = Pose(static_cast<int>(i));
      pose.translation() -= x.posts[post[i]];
      shifted.push_back(pose);
    }
    return shifted;
  }
};

// The covariance of multi_pivot.h (the per-block Newey-West sandwich and
// the tracker's field) for a model whose estimating equations in theta
// (p parameters) have used frame i's terms `frame_terms(i)`; `to_blocks`
// (Size() x p) maps theta to the blocks, empty when theta is them. The
// field acts through problem's poses at x, weighted with `field_metric`
// and `field_loss` (nullptr: least squares). Fills out's covariances,
// regions, degrees of freedom, bandwidth and autocorrelation; reads
// out->frame_weights.
void MultiPivotCovariance(
    const MultiPivotProblem& problem, const MultiPivotSolution& x, int p,
    const FrameTermsFn& frame_terms, const Eigen::MatrixXd& to_blocks,
    const Eigen::Matrix3d& field_metric, const ceres::LossFunction* field_loss,
    const CorrelatedCovarianceOptions& options,
    const TrackerErrorModel& tracker, MultiPivotEstimate* out);

// Refits with `loss` and returns the inlier noise of the fit's residual
// norms (as its loss sees them), re-estimated from `previous` when given.
using MultiPivotRefit =
    std::function<NoiseScale(const LossOptions& loss, const NoiseScale*)>;

// Whether the options ask for the loss scale from the data.
bool ChoosesScale(const MultiPivotOptions& options);

// Stage 2 of multi_pivot.h for either model, from `noise` (of the start;
// used only when ChoosesScale): the loss scale from the data until it
// settles, else one refit with the given loss. A residual norm of
// `norm_per_scale` is one unit of the loss's scale (sqrt(n) for the marker
// model, whose loss acts on a frame's RMS marker distance). Sets out->loss
// and out->scale (but inlier_fraction).
void SettleMultiPivotScale(const MultiPivotOptions& options,
                           double norm_per_scale, NoiseScale noise,
                           const MultiPivotRefit& refit,
                           MultiPivotEstimate* out);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_MULTI_PIVOT_INTERNAL_H_
