// The check of the pose model's tool-frame weighting (Hausman's test,
// ciscal/solvers/uncertainty/pose_metric_check.h): the difference covariance
// against the scatter of simulated differences, the test's size where the
// weighting holds, the model error it adds where it is rejected.

#include "ciscal/solvers/uncertainty/pose_metric_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "ciscal/sim/random.h"
#include "ciscal/sim/synthetic_realistic.h"
#include "ciscal/solvers/estimators/pivot_robust.h"
#include "ciscal/solvers/registration/registration.h"
#include "ciscal/solvers/uncertainty/pivot_correlated_covariance.h"

namespace ciscal {
namespace {

std::vector<Rigid3> TrackerPoses(const RealisticPivotRecording& truth) {
  std::vector<Rigid3> poses;
  for (const PointCloud& frame : truth.recording.frames) {
    poses.push_back(
        Register(RegistrationMethod::kHorn, truth.recording.geometry, frame));
  }
  return poses;
}

TEST(Hotelling3PValue, MatchesChiSquareAndF) {
  EXPECT_NEAR(Hotelling3PValue(7.8147, 1e9), 0.05, 1e-4);  // chi^2_3(0.95)
  EXPECT_NEAR(Hotelling3PValue(Hotelling3Quantile95(12.0), 12.0), 0.05, 1e-9);
  EXPECT_GT(Hotelling3PValue(7.8147, 12.0), 0.05);  // heavier tail
}

TEST(PoseMetricCheck, SameModelTwiceDiffersByNothing) {
  RealisticPivotScenario scenario;
  Rng rng(7);
  const std::vector<Rigid3> poses =
      TrackerPoses(GenerateRealisticPivotRecording(scenario, &rng));
  RobustPivotOptions options;
  options.metric_check_level = 0.0;
  const RobustPivotEstimate fit = EstimatePivotRobustFromPoses(poses, options);
  const CorrelatedPivotUncertainty d = PoseModelDifferenceUncertainty(
      poses, fit.estimate, fit.loss, fit.estimate, fit.loss);
  EXPECT_LT(d.covariance.norm(), 1e-12);
}

// Seeds 900-1099, 200 clean recordings (300 frames, 400 mm tip) with AR(1)
// orientation error, where the weighting holds: the weighted - isotropic
// post differences scatter as the mean predicted covariance says (measured
// 0.75 of it in trace), and the test at 5% rejects 13% of them: it is
// oversized, because one recording's correlation-aware covariance varies
// more than its degrees of freedom say (hence the default level 1e-3).
TEST(PoseMetricCheck, DifferenceCovarianceMatchesTheScatterWhereTheModelHolds) {
  RealisticPivotScenario scenario;
  scenario.orientation_error_deg = 0.1;
  constexpr int kTrials = 200;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d predicted = Eigen::Matrix3d::Zero();
  int rejected = 0;
  for (int t = 0; t < kTrials; ++t) {
    Rng rng = TrialRng(900, t);
    const std::vector<Rigid3> poses =
        TrackerPoses(GenerateRealisticPivotRecording(scenario, &rng));
    RobustPivotOptions options;
    options.metric_check_level = 0.0;
    const RobustPivotEstimate weighted =
        EstimatePivotRobustFromPoses(poses, options);
    options.tool_frame_metric = false;
    const RobustPivotEstimate isotropic =
        EstimatePivotRobustFromPoses(poses, options);
    const PoseMetricCheck check =
        CheckPoseMetric(poses, weighted.estimate, weighted.loss,
                        isotropic.estimate, isotropic.loss, {}, 0.05);
    ASSERT_TRUE(check.done);
    rejected += check.rejected;
    scatter += check.post_difference_mm * check.post_difference_mm.transpose();
    predicted +=
        PoseModelDifferenceUncertainty(poses, weighted.estimate, weighted.loss,
                                       isotropic.estimate, isotropic.loss)
            .covariance.bottomRightCorner<3, 3>();
  }
  const double ratio = scatter.trace() / predicted.trace();
  RecordProperty("trace_ratio", std::to_string(ratio));
  RecordProperty("rejected_at_5_percent", rejected);
  std::printf("scatter / predicted trace %.3f, rejected %d of %d at 5%%\n",
              ratio, rejected, kTrials);
  EXPECT_GT(ratio, 0.6);
  EXPECT_LT(ratio, 1.35);
  EXPECT_GE(rejected, 2);
  EXPECT_LE(rejected, 32);
}

TEST(PoseMetricCheck, RejectionAddsHalfTheDisagreementAsModelError) {
  CorrelatedPivotUncertainty u;
  u.covariance = Eigen::MatrixXd::Identity(6, 6) * 0.01;
  u.quantile_95 = u.tip_quantile_95 = 7.815;
  PoseMetricCheck check;
  check.post_difference_mm = Vec3(4.0, 0.0, 0.0);
  check.tip_difference_mm = Vec3(0.0, -2.0, 0.0);
  EXPECT_EQ(AddModelDisagreement(u, check).covariance, u.covariance);
  check.rejected = true;
  const CorrelatedPivotUncertainty widened = AddModelDisagreement(u, check);
  EXPECT_NEAR(widened.covariance(3, 3), 0.01 + 4.0, 1e-12);
  EXPECT_NEAR(widened.covariance(1, 1), 0.01 + 1.0, 1e-12);
  EXPECT_NEAR(widened.covariance(1, 3), -2.0, 1e-12);
  // The other model's post, 4 mm away, is inside the 95% region.
  EXPECT_LT(MahalanobisSquared(widened.post, check.post_difference_mm),
            widened.quantile_95);
}

}  // namespace
}  // namespace ciscal
