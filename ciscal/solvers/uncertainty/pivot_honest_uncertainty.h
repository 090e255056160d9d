#ifndef CISCAL_SOLVERS_PIVOT_HONEST_UNCERTAINTY_H_
#define CISCAL_SOLVERS_PIVOT_HONEST_UNCERTAINTY_H_

#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/optim/robust_loss.h"
#include "ciscal/solvers/pivot/pivot_types.h"
#include "ciscal/solvers/pivot/pivot_uncertainty_types.h"
#include "ciscal/solvers/uncertainty/pivot_correlated_covariance.h"
#include "ciscal/solvers/uncertainty/tracker_error_model.h"

namespace ciscal {

// The uncertainty every pivot estimate reports as its headline, beside the
// independent-noise one (PivotEstimate::tip, ::post):
//   within = the correlation-aware covariance of this recording
//            (pivot_correlated_covariance.h): the joint marker model's
//            profiled sandwich when the estimate came from it, otherwise
//            the pose model's sandwich at the estimate's solution with the
//            loss it was fitted with (unit weights for methods without a
//            loss, the frames they rejected left out), plus the
//            disagreement of the weighted and isotropic pose models where
//            estimate.metric_check rejected the weighting;
//   total  = within + the tracker's error field (tracker_error_model.h),
//            what another recording of the same tool could differ by.
// `frames` are the marker frames when `marker_model` (the estimate is
// RefinePivotJoint's), else ignored; the estimate's poses are used. Returns
// valid = false (and no throw) when the estimate has fewer than 3 poses.
HonestUncertainty EstimateHonestUncertainty(
    const PivotEstimate& estimate, bool marker_model,
    const std::vector<PointCloud>& frames, const LossOptions& loss,
    const TrackerErrorModel& tracker,
    const CorrelatedCovarianceOptions& options = {});

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_PIVOT_HONEST_UNCERTAINTY_H_
