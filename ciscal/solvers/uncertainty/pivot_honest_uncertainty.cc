#include "ciscal/solvers/uncertainty/pivot_honest_uncertainty.h"

#include "ciscal/solvers/uncertainty/pose_metric_check.h"

namespace ciscal {
namespace {

// The tracker's covariance through `estimate` fitted with `loss`: the
// weighting check's, when it computed it with this model and loss.
Eigen::Matrix<double, 6, 6> TrackerCovariance(
    const PivotEstimate& estimate, const LossOptions& loss,
    const TrackerErrorModel& tracker) {
  const PoseMetricCheck& check = estimate.metric_check;
  const TrackerErrorModel& used = check.tracker;
  if (check.tracker_covariance_done &&
      used.accuracy_mm == tracker.accuracy_mm &&
      used.correlation_length_mm == tracker.correlation_length_mm &&
      used.num_modes == tracker.num_modes && used.seed == tracker.seed &&
      check.weighted_loss.type == loss.type &&
      check.weighted_loss.scale_mm == loss.scale_mm &&
      check.weighted_loss.scale2_mm == loss.scale2_mm) {
    return check.weighted_tracker_covariance;
  }
  return TrackerErrorCovariance(estimate.poses, estimate, loss, tracker);
}

}  // namespace

HonestUncertainty EstimateHonestUncertainty(
    const PivotEstimate& estimate, bool marker_model,
    const std::vector<PointCloud>& frames, const LossOptions& loss,
    const TrackerErrorModel& tracker,
    const CorrelatedCovarianceOptions& options) {
  HonestUncertainty result;
  if (estimate.poses.size() < 3) return result;
  result.within =
      marker_model
          ? MarkerModelCorrelatedUncertainty(frames, estimate, loss, options)
          : AddModelDisagreement(PoseModelCorrelatedUncertainty(
                                     estimate.poses, estimate, loss, options),
                                 estimate.metric_check);
  // The marker model's poses follow a smooth field as a pose recording's
  // do; its loss acts on marker residuals, so the field is propagated
  // through the pose model without one.
  result.total = AddTrackerError(
      result.within,
      TrackerCovariance(estimate, marker_model ? LossOptions{} : loss,
                        tracker));
  result.tip = result.total.tip;
  result.post = result.total.post;
  result.tracker_accuracy_mm = tracker.accuracy_mm;
  result.valid = true;
  return result;
}

}  // namespace ciscal
