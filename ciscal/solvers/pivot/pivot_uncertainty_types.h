#ifndef CISCAL_SOLVERS_PIVOT_UNCERTAINTY_TYPES_H_
#define CISCAL_SOLVERS_PIVOT_UNCERTAINTY_TYPES_H_

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "ciscal/solvers/optim/robust_loss.h"
#include "ciscal/solvers/registration/point_uncertainty.h"

namespace ciscal {

// The types of the honest uncertainty every pivot estimate carries
// (PivotEstimate::honest) and of the tracker error model the options give
// (PivotCalibrationOptions::tracker); what they mean and how they are
// estimated: ciscal/solvers/uncertainty/pivot_correlated_covariance.h,
// ciscal/solvers/uncertainty/tracker_error_model.h,
// ciscal/solvers/uncertainty/pivot_honest_uncertainty.h.

// The correlation-aware uncertainty of a pivot estimate.
struct CorrelatedPivotUncertainty {
  PointUncertainty tip;   // probe frame, semi-axes at tip_quantile_95
  PointUncertainty post;  // tracker frame, semi-axes at quantile_95
  Eigen::Matrix<double, 6, 6> covariance;  // of [tip; post]
  // Bartlett lags L and the lag-1 autocorrelation, chosen from every
  // component; the tip's block may use more lags (its own choice when
  // longer: see pivot_correlated_covariance.cc) and so has its own degrees
  // of freedom and quantile.
  int bandwidth_frames = 0;
  double lag1_autocorrelation = 0.0;
  int tip_bandwidth_frames = 0;
  // K tr(C_post, lag 0) / tr(C_post): how many independent frames the
  // recording is worth, in [1, K].
  double effective_frames = 0.0;
  double degrees_of_freedom = 0.0;  // of the post's block
  double quantile_95 = kChiSquare3Dof95;
  double tip_degrees_of_freedom = 0.0;
  double tip_quantile_95 = kChiSquare3Dof95;
  // The estimate's own independent-noise covariance claimed less
  // precision than the sandwich and was kept (with chi^2_3(0.95)), for the
  // post's block and for the tip's.
  bool model_floor = false;
  bool tip_model_floor = false;
};

// The tracker's spatially varying error
// (ciscal/solvers/uncertainty/tracker_error_model.h).
struct TrackerErrorModel {
  double accuracy_mm = 0.0;  // 3D RMS over the volume; 0: no tracker error
  double correlation_length_mm = 200.0;
  int num_modes = 128;
  uint64_t seed = 1;
};

// Named trackers and their stated 3D RMS volumetric accuracy (mm) for a
// single marker:
//   none             0
//   polaris_vicra    0.25  (NDI's Vicra user guide: <= 0.25 mm 3D RMS)
//   polaris_spectra  0.25  (NDI's figure for the pyramid volume)
//   polaris_vega     0.12  (NDI's figure; quoted from the issue, not
//                           checked against an NDI document here)
// Throws InputError listing the names on an unknown one.
double TrackerAccuracyMm(const std::string& tracker);
const std::vector<std::string>& TrackerNames();

// Throws InputError on a negative or non-finite accuracy, a non-positive
// correlation length or fewer than 1 mode.
void ValidateTrackerErrorModel(const TrackerErrorModel& model);

// The headline uncertainty of a pivot estimate
// (ciscal/solvers/uncertainty/pivot_honest_uncertainty.h).
struct HonestUncertainty {
  bool valid = false;
  PointUncertainty tip;  // total; semi-axes at total.quantile_95
  PointUncertainty post;
  CorrelatedPivotUncertainty within;
  CorrelatedPivotUncertainty total;
  double tracker_accuracy_mm = 0.0;
};

// The outcome of CheckPoseMetric
// (ciscal/solvers/uncertainty/pose_metric_check.h): whether the tool-frame
// weighting of the pose model held on the recording.
struct PoseMetricCheck {
  bool done = false;  // false: not run (another method, or switched off)
  Eigen::Vector3d post_difference_mm = Eigen::Vector3d::Zero();  // weighted
  Eigen::Vector3d tip_difference_mm = Eigen::Vector3d::Zero();   // - isotropic
  double statistic = 0.0;           // Hotelling's T^2 of the post difference
  double degrees_of_freedom = 0.0;  // of its covariance
  double p_value = 1.0;
  double level = 0.0;  // the test's size
  // p_value < level: the honest covariance takes in the disagreement.
  bool rejected = false;
  // The tracker field's covariance through the weighted fit, which the check
  // computes on its way (TrackerErrorCovariance with `tracker` and
  // `weighted_loss`), for its total uncertainty (EstimateHonestUncertainty)
  // not to compute it again.
  bool tracker_covariance_done = false;
  Eigen::Matrix<double, 6, 6> weighted_tracker_covariance =
      Eigen::Matrix<double, 6, 6>::Zero();
  TrackerErrorModel tracker;
  LossOptions weighted_loss;
};

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_PIVOT_UNCERTAINTY_TYPES_H_
