#ifndef CISCAL_SOLVERS_MULTI_PIVOT_H_
#define CISCAL_SOLVERS_MULTI_PIVOT_H_

#include <optional>
#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/optim/loss_scale.h"
#include "ciscal/solvers/optim/robust_loss.h"
#include "ciscal/solvers/pivot/pivot_uncertainty_types.h"
#include "ciscal/solvers/registration/point_uncertainty.h"
#include "ciscal/solvers/uncertainty/pivot_correlated_covariance.h"

namespace ciscal {

// One tip and several posts from one recording (landmark digitizing), the
// pose model of pivot_robust.h with a post per frame's episode:
//   min_{tip, q_1..q_P} sum_k rho(|S R_k^T (R_k tip + p_k - q_e(k))|^2)
// over the frames k with a post e(k) (unused frames have none), S the
// tool-frame metric (ciscal/solvers/uncertainty/pivot_pose_metric.h, det S = 1;
// re-estimated from the weighted residuals at every step, feasible GLS) or the
// identity. The problem is linear in (tip, q): it is solved by iteratively
// reweighted least squares on its 3 + 3P normal equations to the M-estimate's
// stationary point, with the loss scale chosen from the data as for one
// post (AutoLossScale at the rejection_quantile radius of the inlier noise,
// EstimatePoseNoise, until the scale settles). With a known tip only the
// posts are estimated (each the weighted mean of F_k tip in the metric).
//
// Covariance: the sandwich H^-1 S H^-1 of pivot_correlated_covariance.h on
// the same estimating equations, S the Bartlett (Newey-West) long-run
// covariance of the frames' influence psi_k = H^-1 w_k J_k^T e_k in time
// order, one bandwidth M from every component (Andrews), and per block
// (the tip, each post) its own small-sample correction (the leverage of its
// own frames: a post is determined by its episodes' frames only, about
// 1 / K_post each) and its own degrees of freedom nu = min(K_b - 2,
// 1.5 K_b / M), K_b the frames of weight >= kRejectedWeight the block rests
// on, for its Hotelling 95% quantile. Total = that + the tracker's error
// field (tracker_error_model.h, TrackerFieldResponse with a post per
// episode: posts in different parts of the volume err differently), its
// degrees of freedom grown by Satterthwaite's rule as for one post; the
// metric allows for the field as EstimatePoseMetric does.
struct MultiPivotOptions {
  LossOptions loss{LossType::kArctan, 1.0, 1.0};
  bool auto_scale = true;  // false: loss.scale_mm as given
  double rejection_quantile = 0.999;
  bool tool_frame_metric = true;
  std::optional<Vec3> known_tip;
  TrackerErrorModel tracker;  // accuracy 0: none
  int max_scale_refinements = 10;
  double scale_tolerance = 0.01;
  int max_iterations = 200;
  CorrelatedCovarianceOptions covariance;

  // Throws InputError naming the first bad option.
  void Validate() const;
};

struct MultiPivotEstimate {
  Vec3 tip = Vec3::Zero();
  std::vector<Vec3> posts;
  // Of [tip; q_1; ...; q_P] (the tip's block zero when it was given):
  // total (with the tracker's field) and within the recording.
  Eigen::MatrixXd covariance;
  Eigen::MatrixXd covariance_within;
  double tracker_accuracy_mm = 0.0;
  // The total's, semi-axes at each block's Hotelling 95% quantile; tip.valid is
  // false when the tip was given.
  PointUncertainty tip_uncertainty;
  std::vector<PointUncertainty> post_uncertainty;
  double tip_degrees_of_freedom = 0.0;
  std::vector<double> post_degrees_of_freedom;
  int bandwidth_frames = 0;  // the longest of the blocks' Bartlett lags
  double lag1_autocorrelation = 0.0;  // pooled over the influence
  // Per frame of the recording (0 for the unused ones): |S R_k^T e_k| and
  // the loss's weight rho'(s) / rho'(0); rejected_frames are the used frames
  // of weight below kRejectedWeight, ascending.
  std::vector<double> frame_residuals_mm;
  std::vector<double> frame_weights;
  std::vector<int> rejected_frames;
  LossOptions loss;  // as used, with the chosen scale
  LossScaleReport scale;
  Eigen::Matrix3d metric = Eigen::Matrix3d::Identity();
  int used_frames = 0;
};

// `post_of_frame[k]` in [0, num_posts) or -1 (unused); every post needs 3
// frames or more. Throws InputError on bad options, a post without frames,
// or rotations that do not determine the tip.
MultiPivotEstimate SolveMultiPivot(const std::vector<Rigid3>& poses,
                                   const std::vector<int>& post_of_frame,
                                   int num_posts,
                                   const MultiPivotOptions& options = {});

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_MULTI_PIVOT_H_
