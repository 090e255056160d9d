// The robust pivot calibration: normal equations, consensus, the
// scikit-surgery RANSAC peer, the robust estimator on synthetic recordings
// and on the shared real recording.

#include "ciscal/solvers/estimators/pivot_robust.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <functional>

#include "ciscal/core/error.h"
#include "ciscal/core/pose_io.h"
#include "ciscal/sim/synthetic.h"
#include "ciscal/solvers/estimators/pivot_sksurgery_ransac.h"
#include "ciscal/solvers/pivot/pivot_consensus.h"
#include "ciscal/solvers/pivot/pivot_normal_equations.h"
#include "ciscal/solvers/pivot/probe_poses.h"
#include "ciscal/solvers/registration/registration.h"
#include "ciscal/solvers/uncertainty/tracker_error_model.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

SyntheticPivot Recording(uint64_t seed, int frames, double outliers,
                         double sigma) {
  Rng rng(seed);
  PivotScenario scenario;
  scenario.num_frames = frames;
  scenario.outlier_fraction = outliers;
  scenario.noise_sigma_mm = sigma;
  return GeneratePivotRecording(scenario, &rng);
}

// The poses a tracker would report: its tool definition registered onto
// the noisy markers.
std::vector<Rigid3> TrackerPoses(const SyntheticPivot& rec) {
  std::vector<Rigid3> poses;
  for (const PointCloud& frame : rec.frames) {
    poses.push_back(Register(RegistrationMethod::kHorn, rec.geometry, frame));
  }
  return poses;
}

std::vector<int> Inliers(const std::vector<bool>& mask) {
  std::vector<int> frames;
  for (size_t k = 0; k < mask.size(); ++k) {
    if (mask[k]) frames.push_back(static_cast<int>(k));
  }
  return frames;
}

std::vector<int> Complement(const std::vector<int>& frames, int n) {
  std::vector<int> rest;
  for (int k = 0; k < n; ++k) {
    if (!std::binary_search(frames.begin(), frames.end(), k)) rest.push_back(k);
  }
  return rest;
}

TEST(PivotNormalEquations, SameOptimumAsTheStackedSvd) {
  const SyntheticPivot rec = Recording(11, 40, 0.0, 0.3);
  const std::vector<Rigid3> poses = TrackerPoses(rec);
  PivotNormalEquations equations;
  for (const Rigid3& pose : poses) equations.Add(pose);
  Vec3 tip, post;
  ASSERT_TRUE(equations.Solve(&tip, &post));
  const int n = static_cast<int>(poses.size());
  Eigen::MatrixXd a(3 * n, 6);
  Eigen::VectorXd b(3 * n);
  for (int k = 0; k < n; ++k) {
    a.block<3, 3>(3 * k, 0) = poses[k].linear();
    a.block<3, 3>(3 * k, 3) = -Eigen::Matrix3d::Identity();
    b.segment<3>(3 * k) = -poses[k].translation();
  }
  const Eigen::VectorXd svd =
      a.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(b);
  EXPECT_LT((tip - svd.head<3>()).norm(), 1e-9 * svd.head<3>().norm());
  EXPECT_LT((post - svd.tail<3>()).norm(), 1e-9 * svd.tail<3>().norm());
}

TEST(PivotNormalEquations, WeightsSelectFramesAndTwoFramesAreSingular) {
  const SyntheticPivot rec = Recording(12, 30, 0.0, 0.3);
  const std::vector<Rigid3> poses = TrackerPoses(rec);
  PivotNormalEquations weighted, subset;
  for (size_t k = 0; k < poses.size(); ++k) {
    weighted.Add(poses[k], k % 3 == 0 ? 2.0 : 0.0);
    if (k % 3 == 0) subset.Add(poses[k]);
  }
  Vec3 tip_w, post_w, tip_s, post_s;
  ASSERT_TRUE(weighted.Solve(&tip_w, &post_w));
  ASSERT_TRUE(subset.Solve(&tip_s, &post_s));
  EXPECT_LT((tip_w - tip_s).norm(), 1e-9);
  EXPECT_LT((post_w - post_s).norm(), 1e-9);

  // Two frames: R_1 - R_2 has rank 2, the tip is undetermined along the
  // relative rotation's axis; the curvature's eigenvalues say so.
  PivotNormalEquations two;
  two.Add(poses[0]);
  two.Add(poses[1]);
  EXPECT_FALSE(two.Solve(&tip_w, &post_w, 1e-9));
  const Eigen::AngleAxisd relative(poses[0].linear().transpose() *
                                   poses[1].linear());
  const Eigen::Vector3d eigenvalues =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(two.Curvature())
          .eigenvalues();
  EXPECT_NEAR(eigenvalues[0], 0.0, 1e-12);
  EXPECT_NEAR(eigenvalues[1], std::pow(std::sin(relative.angle() / 2), 2),
              1e-12);
}

TEST(SamplesNeeded, StandardFormula) {
  EXPECT_EQ(SamplesNeeded(0.5, 0.999), 52);   // log(0.001) / log(7/8)
  EXPECT_EQ(SamplesNeeded(0.72, 0.999), 15);  // 14.8
  EXPECT_EQ(SamplesNeeded(1.0, 0.999), 1);
  EXPECT_EQ(SamplesNeeded(0.0, 0.999), std::numeric_limits<int>::max());
}

// Every slipped frame is outside the consensus; of the good frames, the
// 99.9% radius of a noise level estimated from ~40 of them leaves out a few
// (the estimate is itself uncertain by about 10%).
TEST(PivotConsensus, FindsTheSlippedFramesAndIsDeterministic) {
  int good = 0, good_left_out = 0;
  for (uint64_t seed = 21; seed < 31; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const SyntheticPivot rec = Recording(seed, 60, 0.28, 0.1);
    const std::vector<Rigid3> poses = TrackerPoses(rec);
    ConsensusOptions options;
    options.seed = seed;
    const ConsensusResult result = PivotConsensus(poses, options);
    const std::vector<int> outside = Complement(Inliers(result.inliers), 60);
    EXPECT_TRUE(std::includes(outside.begin(), outside.end(),
                              rec.outlier_frames.begin(),
                              rec.outlier_frames.end()));
    good += 60 - static_cast<int>(rec.outlier_frames.size());
    good_left_out += outside.size() - rec.outlier_frames.size();
    EXPECT_TRUE(result.threshold_from_data);
    EXPECT_EQ(result.seed, seed);
    EXPECT_LT((result.pivot.post - rec.post).norm(), 0.5);
    EXPECT_LT(result.threshold_mm, 5.0);  // below the smallest slip
    EXPECT_GT(result.noise.dof, 1.5);     // the tip error is nearly planar
    EXPECT_LT(result.noise.dof, 2.7);
    // The stopping rule: at least the least-median bootstrap, no more than
    // the bound.
    EXPECT_GE(result.samples, SamplesNeeded(0.5, options.confidence));
    EXPECT_LE(result.samples, options.max_samples);
    const ConsensusResult again = PivotConsensus(poses, options);
    EXPECT_EQ(again.pivot.tip, result.pivot.tip);
    EXPECT_EQ(again.samples, result.samples);
  }
  EXPECT_LE(good_left_out, 0.03 * good);
}

TEST(PivotConsensus, GivenThresholdAndRefusals) {
  const SyntheticPivot rec = Recording(41, 30, 0.2, 0.1);
  const std::vector<Rigid3> poses = TrackerPoses(rec);
  ConsensusOptions options;
  options.threshold_mm = 3.0;
  const ConsensusResult result = PivotConsensus(poses, options);
  EXPECT_FALSE(result.threshold_from_data);
  EXPECT_EQ(result.threshold_mm, 3.0);
  EXPECT_EQ(Inliers(result.inliers), Complement(rec.outlier_frames, 30));

  options.confidence = 1.0;
  EXPECT_THROW(PivotConsensus(poses, options), InputError);
  EXPECT_THROW(PivotConsensus({poses[0], poses[1]}), InputError);
  // Rotations about one axis only: every sample is degenerate.
  std::vector<Rigid3> one_axis;
  for (int k = 0; k < 10; ++k) {
    one_axis.push_back(
        MakeRigid(Eigen::AngleAxisd(0.1 * k, Vec3::UnitZ()).toRotationMatrix(),
                  Vec3(k, 0, 0)));
  }
  EXPECT_THROW(PivotConsensus(one_axis), InputError);
}

// A case worked by hand: 20 exact frames (tip (0, 0, -100), post 0) and 5
// frames translated 10 mm. A sample of 3 exact frames gives the exact model,
// whose inliers (residual < 4 mm) are the 20 exact frames, so the refit is
// exact; a threshold of 20 mm keeps every frame and gives least squares; a
// threshold of 0 keeps none (strictly below), and scikit-surgery fails.
TEST(SksurgeryRansac, WorkedCase) {
  Rng rng(5);
  const Vec3 tip(0, 0, -100);
  std::vector<Rigid3> poses;
  for (int k = 0; k < 25; ++k) {
    const Eigen::Matrix3d rotation =
        (Eigen::AngleAxisd(0.4 * std::sin(k), Vec3::UnitX()) *
         Eigen::AngleAxisd(0.4 * std::cos(1.3 * k), Vec3::UnitY()))
            .toRotationMatrix();
    Vec3 translation = -rotation * tip;
    if (k >= 20) translation += Vec3(10, 0, 0);
    poses.push_back(MakeRigid(rotation, translation));
  }
  int found = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    SksurgeryRansacOptions options;
    options.seed = seed;
    // 10 rounds draw a clean sample unless all are contaminated
    // (probability (1 - (20/25)^3)^10 = 0.3%).
    const SksurgeryRansacResult result =
        SolvePivotSksurgeryRansac(poses, options);
    if (result.inlier_frames.size() != 20u) continue;
    ++found;
    EXPECT_LT((result.pivot.tip - tip).norm(), 1e-9);
    EXPECT_LT(result.pivot.post.norm(), 1e-9);
  }
  EXPECT_GE(found, 19);

  SksurgeryRansacOptions wide;
  wide.threshold_mm = 20.0;
  const SksurgeryRansacResult all = SolvePivotSksurgeryRansac(poses, wide);
  EXPECT_EQ(all.inlier_frames.size(), 25u);
  const PivotResult least_squares = SolvePivotAlgebraic(poses);
  EXPECT_LT((all.pivot.post - least_squares.post).norm(), 1e-9);

  // No round reaches a consensus when the threshold is 0.
  SksurgeryRansacOptions none;
  none.threshold_mm = 0.0;
  EXPECT_THROW(SolvePivotSksurgeryRansac(poses, none), InputError);
}

TEST(RobustPivot, ResultStructIsFilledConsistently) {
  const SyntheticPivot rec = Recording(51, 50, 0.2, 0.2);
  const std::vector<Rigid3> poses = TrackerPoses(rec);
  RobustPivotOptions options;
  options.consensus.seed = 9;
  const RobustPivotEstimate robust =
      EstimatePivotRobustFromPoses(poses, options);
  EXPECT_EQ(robust.estimate.residual, PivotResidual::kTipToPost);
  EXPECT_TRUE(robust.consensus_used);
  EXPECT_EQ(robust.seed, 9u);
  EXPECT_EQ(robust.scale.source, LossScaleSource::kAuto);
  EXPECT_EQ(robust.loss.type, LossType::kArctan);
  EXPECT_EQ(robust.loss.scale_mm, robust.scale.scale_mm);
  ASSERT_EQ(robust.frame_weights.size(), poses.size());
  std::vector<int> below;
  for (size_t k = 0; k < poses.size(); ++k) {
    if (robust.frame_weights[k] < kRejectedWeight) below.push_back(k);
  }
  EXPECT_EQ(below, robust.estimate.rejected_frames);
  EXPECT_EQ(robust.estimate.rejected_frames, rec.outlier_frames);
  EXPECT_NEAR(robust.scale.inlier_fraction,
              1.0 - rec.outlier_frames.size() / 50.0, 1e-12);
  EXPECT_TRUE(robust.estimate.post.valid);
  EXPECT_EQ(robust.estimate.poses.size(), poses.size());
  EXPECT_GT(robust.estimate.pivot.rotation_spread_deg, 15.0);

  // A given scale is used as given; least squares needs no consensus.
  options.auto_scale = false;
  options.loss.scale_mm = 2.5;
  const RobustPivotEstimate given =
      EstimatePivotRobustFromPoses(poses, options);
  EXPECT_EQ(given.scale.source, LossScaleSource::kGiven);
  EXPECT_EQ(given.loss.scale_mm, 2.5);
  // Least squares of the isotropic pose model is the closed form's.
  options.loss.type = LossType::kTrivial;
  options.tool_frame_metric = false;
  const RobustPivotEstimate least_squares =
      EstimatePivotRobustFromPoses(poses, options);
  EXPECT_FALSE(least_squares.consensus_used);
  EXPECT_EQ(least_squares.scale.source, LossScaleSource::kNone);
  EXPECT_TRUE(least_squares.estimate.rejected_frames.empty());
  EXPECT_LT(
      (least_squares.estimate.pivot.post - SolvePivotAlgebraic(poses).post)
          .norm(),
      1e-6);

  options.tool_frame_metric = true;
  options.auto_scale = true;
  options.loss.type = LossType::kTolerant;
  EXPECT_THROW(EstimatePivotRobustFromPoses(poses, options), InputError);
}

// The hidden-recording setting: 28% slipped frames. The default
// robust estimate (auto-scaled Cauchy from the consensus start) against
// scikit-surgery's RANSAC with its defaults, over seeded trials.
TEST(RobustPivot, BeatsSksurgeryRansacWith28PercentSlippedFrames) {
  constexpr int kTrials = 100;
  double robust_squares = 0.0, ransac_squares = 0.0, markers_squares = 0.0;
  int ransac_failures = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const uint64_t seed = 1000 + trial;
    const SyntheticPivot rec = Recording(seed, 40, 0.28, 0.25);
    const std::vector<Rigid3> poses = TrackerPoses(rec);
    RobustPivotOptions options;
    options.consensus.seed = seed;
    options.refine.compute_covariance = false;
    const RobustPivotEstimate robust =
        EstimatePivotRobustFromPoses(poses, options);
    robust_squares += (robust.estimate.pivot.post - rec.post).squaredNorm();
    const RobustPivotEstimate markers =
        EstimatePivotRobust(rec.frames, options);
    markers_squares += (markers.estimate.pivot.post - rec.post).squaredNorm();
    SksurgeryRansacOptions ransac_options;
    ransac_options.seed = seed;
    try {
      ransac_squares +=
          (SolvePivotSksurgeryRansac(poses, ransac_options).pivot.post -
           rec.post)
              .squaredNorm();
    } catch (const InputError&) {
      ++ransac_failures;  // counted apart: scikit-surgery raises
    }
  }
  const double robust_rmse = std::sqrt(robust_squares / kTrials);
  const double markers_rmse = std::sqrt(markers_squares / kTrials);
  const double ransac_rmse =
      std::sqrt(ransac_squares / (kTrials - ransac_failures));
  RecordProperty("robust_pose_post_rmse_mm", std::to_string(robust_rmse));
  RecordProperty("robust_markers_post_rmse_mm", std::to_string(markers_rmse));
  RecordProperty("sksurgery_ransac_post_rmse_mm", std::to_string(ransac_rmse));
  std::printf(
      "post RMSE over %d trials: robust pose %.3f mm, robust markers "
      "%.3f mm, scikit-surgery RANSAC %.3f mm (%d failures)\n",
      kTrials, robust_rmse, markers_rmse, ransac_rmse, ransac_failures);
  EXPECT_LT(robust_rmse, ransac_rmse);
  EXPECT_LT(markers_rmse, robust_rmse);
}

TEST(RobustPivot, MarkerModelFindsTheSlippedFrames) {
  int good = 0, good_rejected = 0;
  for (uint64_t seed = 61; seed < 71; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const SyntheticPivot rec = Recording(seed, 30, 0.2, 0.2);
    RobustPivotOptions options;
    options.consensus.seed = seed;
    const RobustPivotEstimate robust = EstimatePivotRobust(rec.frames, options);
    EXPECT_EQ(robust.estimate.residual, PivotResidual::kMarkerDistance);
    const std::vector<int>& rejected = robust.estimate.rejected_frames;
    EXPECT_TRUE(std::includes(rejected.begin(), rejected.end(),
                              rec.outlier_frames.begin(),
                              rec.outlier_frames.end()));
    good += 30 - static_cast<int>(rec.outlier_frames.size());
    good_rejected += rejected.size() - rec.outlier_frames.size();
    EXPECT_NEAR(robust.scale.noise.sigma_mm, 0.2, 0.05);
    EXPECT_LT((robust.estimate.pivot.post - rec.post).norm(), 1.0);
    EXPECT_TRUE(robust.estimate.post.valid);
  }
  EXPECT_LE(good_rejected, 0.03 * good);
}

TEST(RobustPivot, RealRecordingRejectsAtMostOneFifth) {
  const std::string dir = RealPivotRecordingDir();
  if (dir.empty()) GTEST_SKIP() << "no shared real recording";
  const PoseRecording recording = ReadPoseRecording(dir);
  ASSERT_EQ(recording.poses.size(), 1151u);
  RobustPivotOptions options;  // as pivot_app runs it: told the tracker
  options.tracker.accuracy_mm = TrackerAccuracyMm("polaris_spectra");
  const RobustPivotEstimate robust =
      EstimatePivotRobustFromPoses(recording.poses, options);
  const double rejected =
      static_cast<double>(robust.estimate.rejected_frames.size()) / 1151;
  std::printf(
      "real recording: rejected %.1f%%, scale %.3f mm, sigma %.3f mm, "
      "dof %.2f\n",
      100 * rejected, robust.scale.scale_mm, robust.scale.noise.sigma_mm,
      robust.scale.noise.dof);
  EXPECT_LE(rejected, 0.20);
  EXPECT_GT(rejected, 0.0);  // the slip-like segments 489-523, 721-734
  EXPECT_NEAR(robust.scale.inlier_fraction, 1.0 - rejected, 1e-12);
  // The closed form (scikit-surgery's numbers) is 6.7 mm away, 5.8 of them
  // along x, where this recording's 54 degrees of rotation determine the
  // post least (the tip's length trades against it): the weighted model
  // takes the post mostly from the positions, the closed form from the
  // orientations, and the real data do not make the two agree. Far more
  // than that would be a different answer, not a cleaner one.
  const Vec3 closed_post(-805.285, -85.448, -2112.066);
  EXPECT_LT((robust.estimate.pivot.post - closed_post).norm(), 8.0);
  const RobustPivotEstimate again =
      EstimatePivotRobustFromPoses(recording.poses, options);
  EXPECT_EQ(again.estimate.pivot.post, robust.estimate.pivot.post);

  // With no ground truth, repeatability is the evidence: the four quarters'
  // posts lie closer together than the closed form's (RMS distance from
  // their mean 3.7 against 4.5 mm; along y and z 0.5 against 3.6 mm).
  auto spread =
      [&](const std::function<Vec3(const std::vector<Rigid3>&)>& solve) {
        std::vector<Vec3> posts;
        for (int q = 0; q < 4; ++q) {
          const auto begin = recording.poses.begin() + q * 1151 / 4;
          const auto end = recording.poses.begin() + (q + 1) * 1151 / 4;
          posts.push_back(solve(std::vector<Rigid3>(begin, end)));
        }
        Vec3 mean = Vec3::Zero();
        for (const Vec3& p : posts) mean += p / 4.0;
        double sum = 0.0;
        for (const Vec3& p : posts) sum += (p - mean).squaredNorm();
        return std::sqrt(sum / 4.0);
      };
  const double weighted = spread([&](const std::vector<Rigid3>& part) {
    return EstimatePivotRobustFromPoses(part, options).estimate.pivot.post;
  });
  const double closed = spread([](const std::vector<Rigid3>& part) {
    return SolvePivotAlgebraic(part).post;
  });
  std::printf(
      "quarters' post spread: weighted default %.2f mm, closed form %.2f mm\n",
      weighted, closed);
  EXPECT_LT(weighted, closed);
}

}  // namespace
}  // namespace ciscal
