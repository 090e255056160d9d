#ifndef CISCAL_SOLVERS_PIVOT_POSE_METRIC_H_
#define CISCAL_SOLVERS_PIVOT_POSE_METRIC_H_

#include <Eigen/Core>
#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/pivot/pivot_uncertainty_types.h"

namespace ciscal {

// The pose model weighted by its residual's covariance in the tool frame
// (generalised least squares):
//   min_{tip, post} sum_k w_k |S R_k^T (F_k tip - post)|^2,
// S the tool-frame metric (square-root information). A tracker's
// orientation error dtheta, seen through the lever from the markers to the
// tip, moves F_k tip by dtheta x R_k (tip - c) (c the markers' centroid),
// perpendicular to the shaft, while the position error moves it by the
// centroid's error, which is small and isotropic: with a 400 mm tip the
// residual is 10x larger across the shaft than along it, and it is fixed in
// the tool frame, not in the tracker's. Weighting it isotropically (the
// algebraic method, PLUS, scikit-surgery) lets the lateral orientation noise
// swamp the precise along-shaft information, which a sphere fitted to the
// tool origins uses alone; the GLS uses both. With the covariance estimated
// from the fit's own residuals and refitted until both settle (feasible GLS,
// Kmenta and Gilbert 1968), it is the maximum-likelihood estimate under
// Gaussian tool-frame errors of unknown covariance.
//
// S is normalised to det S = 1, so |S R_k^T e_k| stays in millimetres (the
// geometric mean of the three axes' standard deviations) and the identity
// is the isotropic model.

// Sigma = sum_k w_k v_k v_k^T / sum_k w_k + Sigma_tracker, v_k = R_k^T
// (F_k tip - post), eigenvalues held at least kMaxMetricAnisotropy^-2 of the
// largest (the along-shaft one is near zero without position noise), then
// S = Sigma^-1/2 scaled to det 1. Sigma_tracker is what a tracker's smooth
// error field (ciscal/solvers/uncertainty/tracker_error_model.h: accuracy a,
// correlation length l) adds to one frame's residual, s^2 I + s^2 / (2 l^2)
// [tip]x [tip]x^T with s^2 = a^2 / 3 (the field at the tool origin, and its
// half curl turning the tip): the residuals cannot show it, since a smooth
// field moves neighbouring frames alike and the fit absorbs much of it, yet it
// limits what the precise along-shaft positions are worth (a field's strain
// moves them). `weights` empty: all 1. The identity when the weighted
// scatter is zero or there are fewer than kMinMetricFrames frames of weight.
inline constexpr double kMaxMetricAnisotropy = 100.0;  // in standard deviation
inline constexpr double kMinMetricFrames = 10.0;
Eigen::Matrix3d EstimatePoseMetric(const std::vector<Rigid3>& poses,
                                   const Vec3& tip, const Vec3& post,
                                   const std::vector<double>& weights = {},
                                   const TrackerErrorModel& tracker = {});

// The same from the residuals v_k = ToolFramePoseResidual(...) already
// computed.
Eigen::Matrix3d PoseMetricFromResiduals(const std::vector<Vec3>& residuals,
                                        const Vec3& tip,
                                        const std::vector<double>& weights,
                                        const TrackerErrorModel& tracker);

// R^T (F tip - post) = tip + R^T (p - post): the pose model's residual in
// the tool frame, before the metric.
inline Vec3 ToolFramePoseResidual(const Rigid3& pose, const Vec3& tip,
                                  const Vec3& post) {
  return tip + pose.linear().transpose() * (pose.translation() - post);
}

// S R^T (F tip - post), the residual the weighted pose model sees.
inline Vec3 WhitenedPoseResidual(const Rigid3& pose, const Vec3& tip,
                                 const Vec3& post,
                                 const Eigen::Matrix3d& metric) {
  return metric * ToolFramePoseResidual(pose, tip, post);
}

// The normal equations of the weighted problem above in O(K) time, O(1)
// memory. With M = S^T S, the tip's equation sum_k w_k M v_k = 0 gives
// tip = mean_w(R_k^T) post - mean_w(R_k^T p_k) for any M, and the post's
//   (sum w R_k M R_k^T - (sum w R_k M) mean_w(R_k^T)) post
//     = sum w R_k M R_k^T p_k - (sum w R_k M) mean_w(R_k^T p_k).
// For M = I it is PivotNormalEquations' problem. Translations relative to
// the first frame's, as there.
class PivotMetricNormalEquations {
 public:
  explicit PivotMetricNormalEquations(const Eigen::Matrix3d& metric);
  void Add(const Rigid3& pose, double weight = 1.0);

  // false (leaving tip and post untouched) when no weight was added or the
  // post's matrix has an eigenvalue below min_eigenvalue (relative to the
  // summed weight): the rotations do not determine the pivot.
  bool Solve(Vec3* tip, Vec3* post, double min_eigenvalue = 1e-12) const;

 private:
  Eigen::Matrix3d information_;  // M = S^T S
  bool has_origin_ = false;
  Vec3 origin_ = Vec3::Zero();
  double weight_ = 0.0;
  Eigen::Matrix3d sum_rotation_t_ = Eigen::Matrix3d::Zero();  // w R^T
  Vec3 sum_rotated_translation_ = Vec3::Zero();               // w R^T p
  Eigen::Matrix3d sum_rm_ = Eigen::Matrix3d::Zero();          // w R M
  Eigen::Matrix3d sum_rmr_ = Eigen::Matrix3d::Zero();         // w R M R^T
  Vec3 sum_rmr_translation_ = Vec3::Zero();                   // w R M R^T p
};

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_PIVOT_POSE_METRIC_H_
