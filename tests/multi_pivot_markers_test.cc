// The marker model of landmark digitizing (issue 13 part 1): one tip and
// every post from the raw markers (solvers/multi_pivot_markers.h) on
// seeded synthetic landmark-digitizing sessions
// (sim/synthetic_multi_pivot.h), against the single-post marker model on
// one episode, and the coverage of its correlation-aware regions.

#include "ciscal/solvers/multi_pivot_markers.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "ciscal/core/error.h"
#include "ciscal/sim/random.h"
#include "ciscal/sim/synthetic_multi_pivot.h"
#include "ciscal/solvers/landmark_digitization.h"
#include "ciscal/solvers/pivot_algebraic.h"
#include "ciscal/solvers/pivot_joint.h"
#include "ciscal/solvers/pivot_methods.h"
#include "ciscal/solvers/pivot_types.h"
#include "ciscal/solvers/probe_poses.h"
#include "ciscal/solvers/registration.h"
#include "ciscal/solvers/tool_frame.h"
#include "tests/multi_pivot_support.h"

namespace ciscal {
namespace {

LandmarkDigitization DigitizeMarkers(const MultiPivotRecording& recording) {
  DigitizationOptions options = OptionsFor(recording);
  options.model = DigitizationModel::kMarkers;
  return DigitizeLandmarks(TrackerPoses(recording), options, recording.frames);
}

// The true episodes' posts per frame (-1 outside them).
std::vector<int> TruePostOfFrame(const MultiPivotRecording& recording) {
  std::vector<int> post;
  for (int e : recording.episode_of_frame) {
    post.push_back(e < 0 ? -1 : recording.episodes[e].post);
  }
  return post;
}

// The Done-when for the marker model: the joint tip error at or
// below the best single-episode calibration's (the single-post robust
// marker model on one episode's markers, best = the smallest claimed 95%
// radius) and within 1.2 times its own bound (RMS error against the RMS
// of its claimed sigma).
TEST(MultiPivotMarkers, JointTipBeatsTheBestSingleEpisode) {
  constexpr int kTrials = 60;
  const PivotMethodInfo& robust = FindPivotMethod("robust_markers");
  PivotCalibrationOptions single;
  single.refine.loss.type = LossType::kArctan;
  single.robust.auto_scale = true;
  double joint_se = 0.0, claimed = 0.0, best_se = 0.0, oracle_se = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    Rng rng = TrialRng(1302, trial);
    const MultiPivotRecording truth =
        GenerateMultiPivotRecording(DoneWhenScenario(), &rng);
    const std::vector<Rigid3> poses = TrackerPoses(truth);
    const LandmarkDigitization result = DigitizeMarkers(truth);
    joint_se += (result.estimate.tip - truth.tip).squaredNorm();
    claimed += result.estimate.tip_uncertainty.covariance.trace();
    double best_radius = 1e300, best_error = 0.0, oracle = 1e300;
    for (const PivotEpisode& episode : result.segmentation.episodes) {
      const int first = episode.first_frame, end = episode.last_frame + 1;
      const std::vector<PointCloud> frames(truth.frames.begin() + first,
                                           truth.frames.begin() + end);
      const std::vector<Rigid3> on(poses.begin() + first, poses.begin() + end);
      const PivotEstimate one = EstimatePivot(robust, frames, single);
      // Its tip from the model's frame to the tool definition's, as
      // pivot_app reports it.
      const Vec3 tip =
          ModelToToolFrame(one.geometry, MarkersInToolFrame(on, frames)) *
          one.pivot.tip;
      const double error = (tip - truth.tip).norm();
      oracle = std::min(oracle, error);
      if (Radius95(HeadlineTip(one)) < best_radius) {
        best_radius = Radius95(HeadlineTip(one));
        best_error = error;
      }
    }
    best_se += best_error * best_error;
    oracle_se += oracle * oracle;
  }
  const double joint = std::sqrt(joint_se / kTrials);
  const double bound = std::sqrt(claimed / kTrials);
  const double best = std::sqrt(best_se / kTrials);
  std::printf(
      "marker model, tip RMSE over %d trials (seeds TrialRng(1302, i)): "
      "joint %.4f mm (claimed RMS %.4f mm), best single episode %.4f mm, "
      "the single episode closest to the truth (an oracle) %.4f mm\n",
      kTrials, joint, bound, best, std::sqrt(oracle_se / kTrials));
  EXPECT_LE(joint, best);
  EXPECT_LE(joint, 1.2 * bound);
}

// Every episode found and put on its post, and the 95% coverage of the tip
// and of every post in 90-98%.
TEST(MultiPivotMarkers, NinetyFivePercentRegionsCover) {
  constexpr int kTrials = 200;
  int tip_covered = 0, post_covered = 0, posts = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    Rng rng = TrialRng(1303, trial);
    const MultiPivotRecording truth =
        GenerateMultiPivotRecording(DoneWhenScenario(), &rng);
    const LandmarkDigitization result = DigitizeMarkers(truth);
    ASSERT_EQ(result.segmentation.episodes.size(), truth.episodes.size());
    ASSERT_EQ(result.estimate.posts.size(), truth.posts.size());
    for (size_t j = 0; j < truth.episodes.size(); ++j) {
      EXPECT_EQ(result.post_of_episode[j], truth.episodes[j].post);
    }
    tip_covered += Covers(result.estimate.tip_uncertainty,
                          result.estimate.tip - truth.tip);
    for (size_t p = 0; p < truth.posts.size(); ++p) {
      post_covered += Covers(result.estimate.post_uncertainty[p],
                             result.estimate.posts[p] - truth.posts[p]);
      ++posts;
    }
  }
  const double tip = static_cast<double>(tip_covered) / kTrials;
  const double post = static_cast<double>(post_covered) / posts;
  std::printf(
      "marker model, 95%% coverage over %d trials (seeds TrialRng(1303, i)): "
      "tip %.1f%%, posts %.1f%% of %d\n",
      kTrials, 100.0 * tip, 100.0 * post, posts);
  EXPECT_GE(tip, 0.90);
  EXPECT_LE(tip, 0.98);
  EXPECT_GE(post, 0.90);
  EXPECT_LE(post, 0.98);
}

// The model's axes are its first frame's (the gauge); the tip in the tool
// frame and its covariance must not depend on which frame that is: the
// recording played backwards gives the same (the Newey-West covariance is
// symmetric in time).
TEST(MultiPivotMarkers, TipCovarianceIsFreeOfTheGauge) {
  Rng rng(31);
  const MultiPivotRecording truth =
      GenerateMultiPivotRecording(DoneWhenScenario(), &rng);
  std::vector<PointCloud> frames = truth.frames;
  std::vector<Rigid3> poses = TrackerPoses(truth);
  std::vector<int> post = TruePostOfFrame(truth);
  const int num_posts = static_cast<int>(truth.posts.size());
  const MultiPivotEstimate forward =
      SolveMultiPivotMarkers(frames, poses, post, num_posts);
  std::reverse(frames.begin(), frames.end());
  std::reverse(poses.begin(), poses.end());
  std::reverse(post.begin(), post.end());
  const MultiPivotEstimate backward =
      SolveMultiPivotMarkers(frames, poses, post, num_posts);
  EXPECT_LT((forward.tip - backward.tip).norm(), 1e-6);
  for (int p = 0; p < num_posts; ++p) {
    EXPECT_LT((forward.posts[p] - backward.posts[p]).norm(), 1e-6);
  }
  const Eigen::Matrix3d f = forward.covariance_within.topLeftCorner<3, 3>();
  const Eigen::Matrix3d b = backward.covariance_within.topLeftCorner<3, 3>();
  EXPECT_GT(f.trace(), 0.0);
  EXPECT_LT((f - b).norm(), 1e-4 * f.norm());
}

// With one post and least squares it is the single-post joint model
// (RefinePivotJoint): the same post, and the same tip in the tool frame.
TEST(MultiPivotMarkers, OnePostIsTheJointModel) {
  MultiPivotScenario scenario;
  scenario.num_posts = 1;
  scenario.slip_probability = 0.0;
  Rng rng(32);
  const MultiPivotRecording truth = GenerateMultiPivotRecording(scenario, &rng);
  std::vector<PointCloud> frames;
  for (size_t k = 0; k < truth.frames.size(); ++k) {
    if (truth.episode_of_frame[k] >= 0) frames.push_back(truth.frames[k]);
  }
  std::vector<Rigid3> poses;
  for (const PointCloud& frame : frames) {
    poses.push_back(Register(RegistrationMethod::kHorn, truth.geometry, frame));
  }
  MultiPivotOptions options;
  options.loss.type = LossType::kTrivial;
  const MultiPivotEstimate multi = SolveMultiPivotMarkers(
      frames, poses, std::vector<int>(frames.size(), 0), 1, options);
  const ProbePoses probe =
      EstimateProbePoses(frames, RegistrationMethod::kHorn);
  RefineOptions refine;
  refine.loss.type = LossType::kTrivial;
  const PivotEstimate joint =
      RefinePivotJoint(frames, probe, SolvePivotAlgebraic(probe.poses), refine);
  const Vec3 joint_tip =
      ModelToToolFrame(joint.geometry, MarkersInToolFrame(poses, frames)) *
      joint.pivot.tip;
  EXPECT_LT((multi.posts[0] - joint.pivot.post).norm(), 1e-6);
  EXPECT_LT((multi.tip - joint_tip).norm(), 1e-6);
  EXPECT_LT((multi.tip - truth.tip).norm(), 0.5);
}

TEST(MultiPivotMarkers, KnownTipGoesWithThePoseModel) {
  DigitizationOptions options;
  options.model = DigitizationModel::kMarkers;
  options.solve.known_tip = Vec3(0, 0, -150);
  EXPECT_THROW(options.Validate(), InputError);
  EXPECT_THROW(SolveMultiPivotMarkers({}, {}, {}, 1, options.solve),
               InputError);
  EXPECT_EQ(ParseDigitizationModel("markers"), DigitizationModel::kMarkers);
  EXPECT_EQ(ParseDigitizationModel("pose"), DigitizationModel::kPose);
  EXPECT_THROW(ParseDigitizationModel("joint"), InputError);
}

}  // namespace
}  // namespace ciscal
