#include "ciscal/solvers/pivot_honest_uncertainty.h"

#include "ciscal/solvers/pose_metric_check.h"

namespace ciscal {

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
      TrackerErrorCovariance(estimate.poses, estimate,
                             marker_model ? LossOptions{} : loss, tracker));
  result.tip = result.total.tip;
  result.post = result.total.post;
  result.tracker_accuracy_mm = tracker.accuracy_mm;
  result.valid = true;
  return result;
}

}  // namespace ciscal
