#ifndef CISCAL_SOLVERS_PIVOT_ROBUST_H_
#define CISCAL_SOLVERS_PIVOT_ROBUST_H_

#include <cstdint>
#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/optim/loss_scale.h"
#include "ciscal/solvers/optim/refine_options.h"
#include "ciscal/solvers/pivot/pivot_algebraic.h"
#include "ciscal/solvers/pivot/pivot_consensus.h"
#include "ciscal/solvers/pivot/pivot_data.h"
#include "ciscal/solvers/pivot/pivot_types.h"
#include "ciscal/solvers/pivot/pivot_uncertainty_types.h"
#include "ciscal/solvers/registration/registration.h"

namespace ciscal {

// The robust pivot calibration, in stages:
//   1. consensus over frames (PivotConsensus: LO-MSAC on the per-frame poses,
//      seeded) gives a start that slipped frames do not pull;
//   2. the loss scale from the data (auto): the inlier noise sigma is
//      re-estimated robustly from the current fit's residual norms
//      (EstimatePoseNoise; for the marker model EstimateNoiseScale on the
//      frames' marker residuals) and the scale set by AutoLossScale so that
//      the loss rejects the residuals outside the radius holding
//      `rejection_quantile` of the inlier noise, refitting until the scale
//      settles (relative change below `scale_tolerance`);
//   3. the robust refinement from that start with that loss: RefinePivotPoses
//      (pose model) or RefinePivotJoint (marker model; the consensus runs on
//      the Horn poses of the frames, the scale on the frames' marker
//      residuals, dof 3n - 3 for n markers);
//   4. pose model weighted in the tool frame: the same stages with the
//      isotropic residual, and CheckPoseMetric (Hausman's test) of the two;
//      where it rejects the weighting, the estimate stays the weighted one
//      and its honest covariance takes in the two models' disagreement
//      (AddModelDisagreement; no check when the isotropic fit fails, e.g.
//      tukey leaves it too few frames). On the real scikit-surgery recording
//      it rejects (the posts lie 5.7 mm apart, p 2e-8).
// Why re-estimate sigma rather than an M-estimator with concomitant scale
// (Huber's proposal 2): the median inside the 95% radius is not moved by the
// outliers at all, while a concomitant scale is an average over the
// weighted residuals, which redescending losses make depend on the start.
//
// For the pose model the scale iterations use iteratively reweighted least
// squares (same stationary point as Ceres' robust Levenberg-Marquardt,
// through PivotNormalEquations, O(K) per step); only the final refinement is
// a Ceres solve. A loss that rejects nothing (trivial: least squares;
// tolerant) skips stages 1 and 2 and starts from the closed form; the
// tolerant loss needs a given scale.
// The defaults (arctan, 99.9%) were chosen by measurement (README): on
// seeded synthetic recordings their post RMSE was 0.99-1.01x that of least
// squares on the true inliers, for both models, without outliers (12
// frames, sigma 0.5 mm) and with 28% slipped frames (40 frames, 0.25 mm);
// cauchy lost 11% there (it keeps pulling on far outliers), huber and
// softl1 2.2-2.9x (marker model). A 95% radius rejects 5% of good frames by
// construction; 99.9% leaves 0.1%.
struct RobustPivotOptions {
  LossOptions loss{LossType::kArctan, 1.0, 1.0};
  bool auto_scale = true;  // false: loss.scale_mm as given
  // false starts from the closed form instead of the consensus (the Ceres
  // pose and marker models of the registry).
  bool consensus_start = true;
  // Pose model: weight the residual by its covariance in the tool frame,
  // estimated from the data (feasible GLS,
  // ciscal/solvers/uncertainty/pivot_pose_metric.h), for every loss; the loss,
  // its scale and the rejection then act on |S R_k^T (F_k tip - post)|. false:
  // the isotropic |F_k tip - post|.
  bool tool_frame_metric = true;
  // The tracker's error field, which the metric allows for (see
  // EstimatePoseMetric); accuracy 0: none.
  TrackerErrorModel tracker;
  ConsensusOptions consensus;
  // Iteration limit, noise sigma and covariance of the Ceres refinement;
  // its `loss` is ignored (the loss above, with the chosen scale, is used).
  RefineOptions refine;
  // The auto scale puts the loss's rejection point at the radius holding
  // this fraction of the inlier noise.
  double rejection_quantile = 0.999;
  // Pose model with the metric: also fit the isotropic model and check the
  // weighting against it at this level
  // (ciscal/solvers/uncertainty/pose_metric_check.h); 0: no check.
  double metric_check_level = 1e-3;
  int max_scale_refinements = 10;
  double scale_tolerance = 0.01;

  // Throws InputError naming the first bad option (the loss too).
  void Validate() const;
};

struct RobustPivotEstimate {
  // tip, post, their independent-noise covariances (ceres::Covariance at the
  // solution, robust weights included), the model's per-frame residuals,
  // rejected frames (weight below kRejectedWeight), the solver's report,
  // the poses used (and for the marker model the refined geometry).
  PivotEstimate estimate;
  // The loss the refinement used, scale_mm the number chosen.
  LossOptions loss;
  LossScaleReport scale;
  // Per frame, rho'(s_k) / rho'(0) at the solution (1 for least squares),
  // with s_k the frame's squared residual norm as the loss sees it
  // (|F_k tip - post|^2; the marker model's summed squared marker
  // residuals). estimate.rejected_frames are those below kRejectedWeight.
  std::vector<double> frame_weights;
  ConsensusResult consensus;  // the start (empty when skipped)
  bool consensus_used = false;
  uint64_t seed = 0;  // consensus.seed, for printing
  // The mean over frames of rho'(s_k), 1 for least squares. Below
  // kMinMeanLossSlope the frames carry (almost) no weight at the solution,
  // whatever the solver says: the tolerant loss does that to residuals below
  // its scale, and its covariance then claims a 95% radius of 10^5 mm.
  // estimate.solver.usable is then false.
  double mean_loss_slope = 1.0;
};

inline constexpr double kMinMeanLossSlope = 1e-3;

// From per-frame poses (a pose recording): the pose model. Checks the poses
// (CheckPivotPoses) first. Throws InputError on bad options, unusable poses,
// or a loss that leaves fewer than 3 frames.
RobustPivotEstimate EstimatePivotRobustFromPoses(
    const std::vector<Rigid3>& poses, const RobustPivotOptions& options = {},
    const PivotOptions& pivot = {});

// From raw marker frames: the marker model (joint, RefinePivotJoint), the
// per-frame poses by `registration` (EstimateProbePoses).
RobustPivotEstimate EstimatePivotRobust(
    const std::vector<PointCloud>& frames,
    const RobustPivotOptions& options = {}, const PivotOptions& pivot = {},
    RegistrationMethod registration = RegistrationMethod::kHorn);

// The registry's entries (ciscal/solvers/methods/pivot_methods.cc), from
// PivotCalibrationOptions (loss: refine.loss; auto scale and seed:
// options.robust): the robust pose and marker models, which start from the
// consensus, and the Ceres pose and marker models, which start from the
// closed form. All four fill PivotEstimate::robust.
PivotEstimate RunRobustPoseModel(const PivotData& data,
                                 const PivotCalibrationOptions& options);
PivotEstimate RunRobustMarkerModel(const PivotData& data,
                                   const PivotCalibrationOptions& options);
PivotEstimate RunPoseModel(const PivotData& data,
                           const PivotCalibrationOptions& options);
PivotEstimate RunMarkerModel(const PivotData& data,
                             const PivotCalibrationOptions& options);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_PIVOT_ROBUST_H_
