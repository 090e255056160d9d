#include "ciscal/solvers/uncertainty/pose_metric_check.h"

#include <Eigen/Cholesky>

#include "ciscal/solvers/uncertainty/tracker_error_model.h"

namespace ciscal {

PoseMetricCheck CheckPoseMetric(const std::vector<Rigid3>& poses,
                                const PivotEstimate& weighted,
                                const LossOptions& weighted_loss,
                                const PivotEstimate& isotropic,
                                const LossOptions& isotropic_loss,
                                const TrackerErrorModel& tracker, double level,
                                const CorrelatedCovarianceOptions& options) {
  PoseMetricCheck check;
  check.level = level;
  check.post_difference_mm = weighted.pivot.post - isotropic.pivot.post;
  check.tip_difference_mm = weighted.pivot.tip - isotropic.pivot.tip;
  if (poses.size() < 3) return check;
  const TrackerFieldSample sample = SampleTrackerField(poses, tracker);
  const Eigen::MatrixXd weighted_response =
      TrackerErrorResponse(poses, weighted, weighted_loss, tracker, &sample);
  check.tracker_covariance_done = true;
  check.weighted_tracker_covariance =
      weighted_response * weighted_response.transpose();
  check.tracker = tracker;
  check.weighted_loss = weighted_loss;
  const Eigen::MatrixXd field =
      weighted_response -
      TrackerErrorResponse(poses, isotropic, isotropic_loss, tracker, &sample);
  const CorrelatedPivotUncertainty difference = AddTrackerError(
      PoseModelDifferenceUncertainty(poses, weighted, weighted_loss, isotropic,
                                     isotropic_loss, options),
      field * field.transpose());
  const Eigen::Matrix3d covariance =
      difference.covariance.bottomRightCorner<3, 3>();
  const Eigen::LLT<Eigen::Matrix3d> ldlt(covariance);
  if (ldlt.info() != Eigen::Success || !(difference.degrees_of_freedom > 2.0)) {
    return check;
  }
  check.statistic =
      check.post_difference_mm.dot(ldlt.solve(check.post_difference_mm));
  check.degrees_of_freedom = difference.degrees_of_freedom;
  check.p_value = Hotelling3PValue(check.statistic, check.degrees_of_freedom);
  check.rejected = check.p_value < level;
  check.done = true;
  return check;
}

CorrelatedPivotUncertainty AddModelDisagreement(
    const CorrelatedPivotUncertainty& uncertainty,
    const PoseMetricCheck& check) {
  if (!check.rejected) return uncertainty;
  CorrelatedPivotUncertainty result = uncertainty;
  Eigen::Matrix<double, 6, 1> d;
  // Half the difference is one standard deviation: the other model's answer
  // then lies two of them away, inside the 95% region.
  d << check.tip_difference_mm / 2.0, check.post_difference_mm / 2.0;
  result.covariance += d * d.transpose();
  RedrawRegions(&result);
  return result;
}

}  // namespace ciscal
