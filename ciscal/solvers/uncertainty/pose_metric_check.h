#ifndef CISCAL_SOLVERS_POSE_METRIC_CHECK_H_
#define CISCAL_SOLVERS_POSE_METRIC_CHECK_H_

#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/optim/robust_loss.h"
#include "ciscal/solvers/pivot/pivot_types.h"
#include "ciscal/solvers/pivot/pivot_uncertainty_types.h"
#include "ciscal/solvers/uncertainty/pivot_correlated_covariance.h"

namespace ciscal {

// Does the tool-frame weighting of the pose model
// (ciscal/solvers/uncertainty/pivot_pose_metric.h) hold on this recording?
// Hausman's specification test (Hausman 1978, "Specification tests in
// econometrics", Econometrica 46(6)): when the per-frame errors are what the
// weighting assumes, the weighted and the isotropic robust fits estimate the
// same post and only their precision differs; when they are not (an error along
// the shaft, which the weighting trusts most: a tip that slides in its divot,
// the tracker's depth error, a field that bends the tool origins' sphere), the
// two go to different points. The statistic is
//   T^2 = d^T C_d^-1 d,   d = post_weighted - post_isotropic,
// with C_d the honest covariance of the difference: the correlation-aware
// sandwich of the two fits' stacked estimating equations
// (PoseModelDifferenceUncertainty), plus the tracker's field propagated
// through both (the difference of their TrackerErrorResponse), so what the
// two share cancels. p is Hotelling's with C_d's degrees of freedom.
// `rejected` is p < level. Each estimate comes with the loss it was
// fitted with; both are from `poses`.
//
// What a rejection does: neither fit is known to be the right one (on
// simulated recordings where the weighting holds, the isotropic fit is 3-9x
// worse, so reporting it after a false rejection is costly; on the real
// recording the isotropic fit agrees with the closed form and the peers),
// so the estimate stays the weighted one and its honest covariance takes
// in half the disagreement as one standard deviation of model error
// (AddModelDisagreement): the region then holds both answers.
PoseMetricCheck CheckPoseMetric(
    const std::vector<Rigid3>& poses, const PivotEstimate& weighted,
    const LossOptions& weighted_loss, const PivotEstimate& isotropic,
    const LossOptions& isotropic_loss, const TrackerErrorModel& tracker,
    double level, const CorrelatedCovarianceOptions& options = {});

// `uncertainty` plus, when `check` rejected the weighting, the disagreement
// D = d d^T / 4, d = [dtip; dpost] (half the difference as one standard
// deviation of model error), its 95% regions redrawn at their quantiles.
CorrelatedPivotUncertainty AddModelDisagreement(
    const CorrelatedPivotUncertainty& uncertainty,
    const PoseMetricCheck& check);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_POSE_METRIC_CHECK_H_
