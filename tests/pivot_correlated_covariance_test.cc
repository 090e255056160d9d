// The correlation-aware (HAC) covariance of pivot estimates and the tracker
// error model, on seeded simulations: coverage of
// the 95% regions, with independent and with time-correlated errors.

#include "ciscal/solvers/uncertainty/pivot_correlated_covariance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ciscal/core/error.h"
#include "ciscal/sim/random.h"
#include "ciscal/sim/synthetic.h"
#include "ciscal/sim/synthetic_realistic.h"
#include "ciscal/solvers/estimators/pivot_joint.h"
#include "ciscal/solvers/estimators/pivot_pose_refine.h"
#include "ciscal/solvers/estimators/pivot_robust.h"
#include "ciscal/solvers/pivot/pivot_algebraic.h"
#include "ciscal/solvers/pivot/probe_poses.h"
#include "ciscal/solvers/registration/registration.h"
#include "ciscal/solvers/uncertainty/pivot_algebraic_uncertainty.h"
#include "ciscal/solvers/uncertainty/pivot_honest_uncertainty.h"
#include "ciscal/solvers/uncertainty/split_consistency.h"
#include "ciscal/solvers/uncertainty/tracker_error_model.h"

namespace ciscal {
namespace {

// The poses a tracker reports: its tool definition (the true geometry)
// registered onto the measured markers.
std::vector<Rigid3> TrackerPoses(const SyntheticPivot& rec) {
  std::vector<Rigid3> poses;
  for (const PointCloud& frame : rec.frames) {
    poses.push_back(Register(RegistrationMethod::kHorn, rec.geometry, frame));
  }
  return poses;
}

bool Covers(const PointUncertainty& u, double quantile, const Vec3& error) {
  return MahalanobisSquared(u, error) <= quantile;
}

TEST(Hotelling3Quantile95, MatchesTheFDistribution) {
  EXPECT_NEAR(Hotelling3Quantile95(1e9), kChiSquare3Dof95, 1e-3);
  // 3 * 22 / 20 * F_{3,20}(0.95) = 3.3 * 3.0984.
  EXPECT_NEAR(Hotelling3Quantile95(22.0), 3.3 * 3.0984, 2e-3);
  // F_{3,5}(0.95) = 5.4095.
  EXPECT_NEAR(Hotelling3Quantile95(7.0), 3.0 * 7.0 / 5.0 * 5.4095, 2e-3);
}

// The mean of an AR(1) series: influence (x_k - mean) / K. The estimated
// variance must match the variance of the mean across trials; lag 0 alone
// (independent frames) is far too small.
TEST(LongRunCovariance, MatchesTheVarianceOfAnAr1Mean) {
  constexpr int kTrials = 400, kFrames = 1000;
  constexpr double kRho = 0.9;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal;
  double sum_means2 = 0.0, sum_estimate = 0.0, sum_iid = 0.0;
  for (int t = 0; t < kTrials; ++t) {
    Eigen::VectorXd x(kFrames);
    x(0) = normal(rng) / std::sqrt(1 - kRho * kRho);
    for (int k = 1; k < kFrames; ++k) x(k) = kRho * x(k - 1) + normal(rng);
    const double mean = x.mean();
    sum_means2 += mean * mean;
    const Eigen::MatrixXd influence =
        ((x.array() - mean) / kFrames).matrix().transpose();
    const LongRunCovariance lrc =
        EstimateLongRunCovariance(influence, 1.0 / kFrames);
    sum_estimate += lrc.covariance(0, 0);
    sum_iid += lrc.covariance_iid(0, 0);
    EXPECT_GT(lrc.bandwidth, 10);
  }
  const double ratio = sum_estimate / sum_means2;
  EXPECT_GT(ratio, 0.85);
  EXPECT_LT(ratio, 1.2);
  EXPECT_LT(sum_iid / sum_means2, 0.1);  // (1 - rho) / (1 + rho) = 0.05
}

// The moving-sum Bartlett sum (linear in frames whatever the
// bandwidth) equals the lag-by-lag sum, for whole and fractional m, m
// beyond the frames included.
TEST(BartlettSum, EqualsTheLagByLagSum) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd x(3, 50);
  for (int k = 0; k < x.cols(); ++k) {
    for (int a = 0; a < 3; ++a) {
      x(a, k) = normal(rng) + (k > 0 ? 0.8 * x(a, k - 1) : 0.0);
    }
  }
  for (const double m : {1.0, 1.5, 3.0, 7.25, 49.9, 60.0}) {
    SCOPED_TRACE(m);
    Eigen::MatrixXd expected = x * x.transpose();
    for (int l = 1; l < m && l < x.cols(); ++l) {
      const Eigen::MatrixXd gamma =
          x.rightCols(x.cols() - l) * x.leftCols(x.cols() - l).transpose();
      expected += (1.0 - l / m) * (gamma + gamma.transpose());
    }
    EXPECT_LT((BartlettSum(x, m) - expected).norm(), 1e-10 * expected.norm());
  }
}

// The small-sample correction alone (the header's tr X(M)): with
// independent translation noise the pose model is linear, so the corrected
// Bartlett sum at a fixed bandwidth is unbiased for sigma^2 H^-1 whatever
// the frames' information. Here the tool sweeps a cone six times within the
// bandwidth (M = 90 of 300 frames), where 1 - b + b^2 / 3 with b = M lev
// would overstate it 1.76-fold (0.97 with tr X(M); seed 23).
TEST(PoseModelCorrelatedUncertainty, CorrectionIsUnbiasedAtAFixedBandwidth) {
  constexpr int kTrials = 300, kFrames = 300;
  constexpr double kSigma = 0.5;
  const Vec3 tip(10.0, -5.0, -150.0), post(20.0, 30.0, -900.0);
  std::vector<Rigid3> truth;
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();
  for (int k = 0; k < kFrames; ++k) {
    const double phase = 2.0 * M_PI * k / 15.0;
    const Eigen::Matrix3d rotation =
        (Eigen::AngleAxisd(0.5 * std::cos(phase), Vec3::UnitX()) *
         Eigen::AngleAxisd(0.5 * std::sin(phase), Vec3::UnitY()))
            .toRotationMatrix();
    truth.push_back(MakeRigid(rotation, post - rotation * tip));
    Eigen::Matrix<double, 3, 6> j;
    j << rotation, -Eigen::Matrix3d::Identity();
    information += j.transpose() * j;
  }
  const Eigen::Matrix<double, 6, 6> expected =
      kSigma * kSigma * information.inverse();
  CorrelatedCovarianceOptions options;
  options.bandwidth = 89;
  std::mt19937_64 rng(23);
  std::normal_distribution<double> normal(0.0, kSigma);
  double tip_trace = 0.0, post_trace = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    std::vector<Rigid3> poses = truth;
    for (Rigid3& pose : poses) {
      for (int a = 0; a < 3; ++a) pose.translation()(a) += normal(rng);
    }
    PivotEstimate estimate;  // no independent-noise floor
    estimate.pivot = SolvePivotAlgebraic(poses);
    const CorrelatedPivotUncertainty hac =
        PoseModelCorrelatedUncertainty(poses, estimate, LossOptions{}, options);
    ASSERT_EQ(hac.bandwidth_frames, 89);
    tip_trace += hac.covariance.topLeftCorner<3, 3>().trace();
    post_trace += hac.covariance.bottomRightCorner<3, 3>().trace();
  }
  const double tip_ratio =
      tip_trace / kTrials / expected.topLeftCorner<3, 3>().trace();
  const double post_ratio =
      post_trace / kTrials / expected.bottomRightCorner<3, 3>().trace();
  EXPECT_NEAR(tip_ratio, 1.0, 0.12);
  EXPECT_NEAR(post_ratio, 1.0, 0.12);
}

// Independent marker noise, 40 frames, the closed form: the HAC region
// covers the true post about as often as the independent one, 90-98%.
TEST(PoseModelCorrelatedUncertainty, CoversUnderIndependentNoise) {
  constexpr int kTrials = 300;
  int covered = 0;
  double ratio_sum = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    Rng rng(5000 + trial);
    PivotScenario scenario;
    scenario.num_frames = 40;
    scenario.noise_sigma_mm = 0.5;
    const SyntheticPivot rec = GeneratePivotRecording(scenario, &rng);
    const std::vector<Rigid3> poses = TrackerPoses(rec);
    const PivotEstimate closed =
        AlgebraicPivotUncertainty(poses, SolvePivotAlgebraic(poses));
    const CorrelatedPivotUncertainty hac =
        PoseModelCorrelatedUncertainty(poses, closed, LossOptions{});
    covered += Covers(hac.post, hac.quantile_95, closed.pivot.post - rec.post);
    ratio_sum += hac.post.covariance.trace() / closed.post.covariance.trace();
  }
  EXPECT_GE(covered, 0.90 * kTrials);
  EXPECT_LE(covered, 0.98 * kTrials);
  EXPECT_NEAR(ratio_sum / kTrials, 1.0, 0.3);
}

// AR(1) orientation error (0.1 degree, correlation time 20 frames) seen
// through a 400 mm tip over 300 frames: the independent-frame region
// collapses, the HAC region keeps its coverage.
TEST(PoseModelCorrelatedUncertainty, CoversUnderCorrelatedOrientationError) {
  constexpr int kTrials = 200;
  int covered = 0, covered_iid = 0;
  double neff_sum = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    Rng rng(6000 + trial);
    RealisticPivotScenario scenario;
    scenario.orientation_error_deg = 0.1;
    const RealisticPivotRecording realistic =
        GenerateRealisticPivotRecording(scenario, &rng);
    const SyntheticPivot& rec = realistic.recording;
    const std::vector<Rigid3> poses = TrackerPoses(rec);
    const PivotEstimate closed =
        AlgebraicPivotUncertainty(poses, SolvePivotAlgebraic(poses));
    const CorrelatedPivotUncertainty hac =
        PoseModelCorrelatedUncertainty(poses, closed, LossOptions{});
    const Vec3 error = closed.pivot.post - rec.post;
    covered += Covers(hac.post, hac.quantile_95, error);
    covered_iid += Covers(closed.post, kChiSquare3Dof95, error);
    neff_sum += hac.effective_frames;
  }
  EXPECT_GE(covered, 0.88 * kTrials);
  EXPECT_LE(covered, 0.99 * kTrials);
  EXPECT_LT(covered_iid, 0.6 * kTrials);
  EXPECT_LT(neff_sum / kTrials, 100.0);  // of 300 frames
}

// The robust default on the real_like recordings (slipped segments,
// a transit, a static tail, AR(1) orientation error through a 400 mm tip):
// the honest regions of tip and post cover 90-98%. On these seeded trials
// (TrialRng(11, i), as bench/scenarios --seed=11 draws them) the tip's
// bandwidth chosen lag by lag alone covered 86.3%: in a tenth of the
// trials the orientation error hid below the marker noise at lag 1.
TEST(PoseModelCorrelatedUncertainty, TipCoversRealLikeRecordings) {
  constexpr int kTrials = 300;
  RealisticPivotScenario scenario;
  scenario.orientation_error_deg = 0.1;
  scenario.slipped_fraction = 0.2;
  scenario.transit_frames = 20;
  scenario.static_tail_frames = 60;
  int tip_covered = 0, post_covered = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    Rng rng = TrialRng(11, trial);
    const SyntheticPivot rec =
        GenerateRealisticPivotRecording(scenario, &rng).recording;
    const std::vector<Rigid3> poses = TrackerPoses(rec);
    const RobustPivotEstimate robust = EstimatePivotRobustFromPoses(poses, {});
    PivotEstimate estimate = robust.estimate;
    estimate.poses = poses;
    const HonestUncertainty honest =
        EstimateHonestUncertainty(estimate, false, {}, robust.loss, {});
    const CorrelatedPivotUncertainty& total = honest.total;
    tip_covered +=
        Covers(total.tip, total.tip_quantile_95, estimate.pivot.tip - rec.tip);
    post_covered +=
        Covers(total.post, total.quantile_95, estimate.pivot.post - rec.post);
  }
  EXPECT_GE(tip_covered, 0.90 * kTrials);
  EXPECT_LE(tip_covered, 0.98 * kTrials);
  EXPECT_GE(post_covered, 0.90 * kTrials);
  EXPECT_LE(post_covered, 0.98 * kTrials);
}

// A robust loss whose scale is far below the residuals down-weights every
// frame; the iid covariance then shrinks, the HAC one must not.
TEST(PoseModelCorrelatedUncertainty, DoesNotShrinkWhenFramesAreDownWeighted) {
  Rng rng(77);
  RealisticPivotScenario scenario;
  scenario.orientation_error_deg = 0.1;
  const SyntheticPivot rec =
      GenerateRealisticPivotRecording(scenario, &rng).recording;
  const std::vector<Rigid3> poses = TrackerPoses(rec);
  const PivotResult start = SolvePivotAlgebraic(poses);
  const PivotEstimate closed = AlgebraicPivotUncertainty(poses, start);
  RefineOptions options;
  options.loss = {LossType::kCauchy, 0.2, 1.0};
  const PivotEstimate robust = RefinePivotPoses(poses, start, options);
  const CorrelatedPivotUncertainty hac_ls =
      PoseModelCorrelatedUncertainty(poses, closed, LossOptions{});
  const CorrelatedPivotUncertainty hac_robust =
      PoseModelCorrelatedUncertainty(poses, robust, options.loss);
  const double ratio = std::sqrt(hac_robust.post.covariance.trace() /
                                 hac_ls.post.covariance.trace());
  EXPECT_GT(ratio, 0.6);
  EXPECT_LT(ratio, 2.0);
  // The iid sigma of the same robust fit claims much more.
  EXPECT_LT(robust.post.covariance.trace(),
            0.25 * hac_robust.post.covariance.trace());
}

// The joint marker model on the course-like setting (12 frames, 6
// markers, 0.5 mm): the profiled sandwich covers 90-98%, the post and the
// tip. The tip is compared relative to the markers: the fitted geometry
// registered onto the true one carries the fitted tip to the true tool
// frame. Its covariance taken in the model's axes (its first frame's,
// tip = -mean h_j) held the first frame's rotation error instead and
// covered 79% (sandwich) and 81% (independent-noise) of the trials.
TEST(MarkerModelCorrelatedUncertainty, CoversUnderIndependentNoise) {
  constexpr int kTrials = 300;
  int covered = 0, tip_covered = 0, tip_covered_iid = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    Rng rng(8000 + trial);
    PivotScenario scenario;
    scenario.noise_sigma_mm = 0.5;
    const SyntheticPivot rec = GeneratePivotRecording(scenario, &rng);
    const ProbePoses probe =
        EstimateProbePoses(rec.frames, RegistrationMethod::kHorn);
    const PivotEstimate joint = RefinePivotJoint(
        rec.frames, probe, SolvePivotAlgebraic(probe.poses), {});
    const CorrelatedPivotUncertainty hac =
        MarkerModelCorrelatedUncertainty(rec.frames, joint, LossOptions{});
    covered += Covers(hac.post, hac.quantile_95, joint.pivot.post - rec.post);
    const Rigid3 to_truth =
        Register(RegistrationMethod::kHorn, joint.geometry, rec.geometry);
    const Eigen::Matrix3d r = to_truth.linear();
    const Vec3 tip_error =
        r.transpose() * (to_truth * joint.pivot.tip - rec.tip);
    tip_covered += Covers(hac.tip, hac.tip_quantile_95, tip_error);
    tip_covered_iid += Covers(joint.tip, kChiSquare3Dof95, tip_error);
  }
  EXPECT_GE(covered, 0.90 * kTrials);
  EXPECT_LE(covered, 0.98 * kTrials);
  EXPECT_GE(tip_covered, 0.90 * kTrials);
  EXPECT_LE(tip_covered, 0.98 * kTrials);
  EXPECT_GE(tip_covered_iid, 0.90 * kTrials);
  EXPECT_LE(tip_covered_iid, 0.98 * kTrials);
}

// Repeated sessions of one tool, a new smooth tracker error field each
// (0.25 mm RMS, 200 mm): within-recording regions miss the true tip, the
// total (within + tracker) covers it 90-98%.
TEST(TrackerErrorCovariance, TotalRegionCoversTheTipOverSessions) {
  constexpr int kSessions = 200;
  Rng tool_rng(99);
  RealisticPivotScenario scenario;
  scenario.noise_sigma_mm = 0.05;
  scenario.field_accuracy_mm = 0.25;
  scenario.geometry = RandomPoints(4, 40.0, &tool_rng);
  TrackerErrorModel model;
  model.accuracy_mm = 0.25;
  int covered_total = 0, covered_within = 0;
  double predicted = 0.0, observed = 0.0;
  for (int session = 0; session < kSessions; ++session) {
    Rng rng(9000 + session);
    const SyntheticPivot rec =
        GenerateRealisticPivotRecording(scenario, &rng).recording;
    const std::vector<Rigid3> poses = TrackerPoses(rec);
    const PivotEstimate closed =
        AlgebraicPivotUncertainty(poses, SolvePivotAlgebraic(poses));
    const CorrelatedPivotUncertainty hac =
        PoseModelCorrelatedUncertainty(poses, closed, LossOptions{});
    const Eigen::Matrix<double, 6, 6> tracker =
        TrackerErrorCovariance(poses, closed, LossOptions{}, model);
    const Vec3 error = closed.pivot.tip - rec.tip;
    const CorrelatedPivotUncertainty total = AddTrackerError(hac, tracker);
    EXPECT_GE(total.degrees_of_freedom, hac.degrees_of_freedom);
    covered_total += Covers(total.tip, total.tip_quantile_95, error);
    covered_within += Covers(hac.tip, hac.tip_quantile_95, error);
    predicted += total.tip.covariance.trace();
    observed += error.squaredNorm();
  }
  EXPECT_GE(covered_total, 0.90 * kSessions);
  EXPECT_LE(covered_total, 0.98 * kSessions);
  // Well short of 90%: the field's error, swept slowly through, partly
  // shows as time correlation (80.5% since the tip's bandwidth also tests
  // blocks of lags; 0.8 before).
  EXPECT_LT(covered_within, 0.85 * kSessions);
  EXPECT_NEAR(observed / predicted, 1.0, 0.3);
}

TEST(TrackerErrorCovariance, ZeroAccuracyAddsNothingAndBadModelsAreRefused) {
  Rng rng(3);
  PivotScenario scenario;
  const SyntheticPivot rec = GeneratePivotRecording(scenario, &rng);
  const std::vector<Rigid3> poses = TrackerPoses(rec);
  const PivotEstimate closed =
      AlgebraicPivotUncertainty(poses, SolvePivotAlgebraic(poses));
  EXPECT_TRUE(TrackerErrorCovariance(poses, closed, {}, {}).isZero());
  TrackerErrorModel bad;
  bad.accuracy_mm = -1.0;
  EXPECT_THROW(ValidateTrackerErrorModel(bad), InputError);
  bad.accuracy_mm = 0.25;
  bad.correlation_length_mm = 0.0;
  EXPECT_THROW(ValidateTrackerErrorModel(bad), InputError);
  EXPECT_EQ(TrackerAccuracyMm("polaris_vega"), 0.12);
  EXPECT_THROW(TrackerAccuracyMm("polaris"), InputError);
}

TEST(SplitScatter, IsAboutOneForHonestSigmasAndPartsAreContiguous) {
  const auto parts = ContiguousParts(10, 4);
  ASSERT_EQ(parts.size(), 4u);
  EXPECT_EQ(parts[0], std::make_pair(0, 3));
  EXPECT_EQ(parts[1], std::make_pair(3, 6));
  EXPECT_EQ(parts[3], std::make_pair(8, 10));
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  double sum = 0.0;
  constexpr int kTrials = 2000;
  for (int t = 0; t < kTrials; ++t) {
    std::vector<Vec3> posts, sigmas;
    for (int i = 0; i < 4; ++i) {
      const Vec3 sigma(0.5 + i, 1.0, 2.0);
      sigmas.push_back(sigma);
      posts.push_back(DrawZyx([&] { return normal(rng); }).cwiseProduct(sigma));
    }
    const double s = SplitScatter(posts, sigmas);
    sum += s * s;
  }
  EXPECT_NEAR(sum / kTrials, 1.0, 0.05);
}

}  // namespace
}  // namespace ciscal
