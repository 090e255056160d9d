// Multi-pivot recordings: episodes, the joint solve of
// one tip and all posts, and its correlation-aware uncertainty, on seeded
// synthetic landmark-digitizing sessions (ciscal/sim/synthetic_multi_pivot.h).

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "ciscal/core/error.h"
#include "ciscal/sim/random.h"
#include "ciscal/sim/synthetic_multi_pivot.h"
#include "ciscal/solvers/digitization/landmark_digitization.h"
#include "ciscal/solvers/methods/pivot_methods.h"
#include "ciscal/solvers/pivot/pivot_types.h"
#include "ciscal/solvers/registration/registration.h"
#include "ciscal/solvers/uncertainty/tracker_error_model.h"
#include "tests/multi_pivot_support.h"

namespace ciscal {
namespace {

TEST(MultiPivot, EveryEpisodeAndPostIsFound) {
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Rng rng(seed);
    const MultiPivotRecording truth =
        GenerateMultiPivotRecording(DoneWhenScenario(), &rng);
    const LandmarkDigitization result =
        DigitizeLandmarks(TrackerPoses(truth), OptionsFor(truth));
    ASSERT_EQ(result.segmentation.episodes.size(), truth.episodes.size());
    ASSERT_EQ(result.estimate.posts.size(), truth.posts.size());
    for (size_t j = 0; j < truth.episodes.size(); ++j) {
      const PivotEpisode& found = result.segmentation.episodes[j];
      const MultiPivotEpisodeTruth& episode = truth.episodes[j];
      // The true episode, give or take the transit frames that come within
      // the gate (up to 0.15 s of them).
      const double slack = std::max(5.0, 0.15 * truth.rate_hz);
      EXPECT_NEAR(found.first_frame, episode.first_frame, slack);
      EXPECT_NEAR(found.last_frame, episode.last_frame, slack);
      EXPECT_EQ(result.post_of_episode[j], episode.post);
    }
  }
}

// The Done-when: the joint tip error at or below the best
// single-episode calibration's (the robust default on one episode's frames,
// best = the smallest claimed 95% radius, as a user would choose) and
// within 1.2 times its own bound (RMS error against the RMS of its claimed
// sigma).
TEST(MultiPivot, JointTipBeatsTheBestSingleEpisode) {
  ExpectJointTipBeatsTheBestSingleEpisode(60, 1300, DigitizationModel::kPose,
                                          "");
}

// 95% coverage of the tip and of every post in 90-98%.
TEST(MultiPivot, NinetyFivePercentRegionsCover) {
  ExpectRegionsCover(200, 1301, DigitizationModel::kPose, "");
}

// With the tip known only the posts are estimated; they lie close to the
// truth and no tip uncertainty is claimed.
TEST(MultiPivot, KnownTipDigitizesThePosts) {
  Rng rng(21);
  const MultiPivotRecording truth =
      GenerateMultiPivotRecording(DoneWhenScenario(), &rng);
  DigitizationOptions options = OptionsFor(truth);
  options.solve.known_tip = truth.tip;
  const LandmarkDigitization result =
      DigitizeLandmarks(TrackerPoses(truth), options);
  EXPECT_EQ(result.estimate.tip, truth.tip);
  EXPECT_FALSE(result.estimate.tip_uncertainty.valid);
  ASSERT_EQ(result.estimate.posts.size(), truth.posts.size());
  for (size_t p = 0; p < truth.posts.size(); ++p) {
    EXPECT_LT((result.estimate.posts[p] - truth.posts[p]).norm(),
              Radius95(result.estimate.post_uncertainty[p]) + 0.1);
  }
}

// With one post the tracker field's covariance is the one-post model's
// (TrackerErrorCovariance) at the same solution; the total is within +
// field.
TEST(MultiPivot, TrackerFieldMatchesTheOnePostModel) {
  MultiPivotScenario scenario;
  scenario.num_posts = 1;
  Rng rng(23);
  const MultiPivotRecording truth = GenerateMultiPivotRecording(scenario, &rng);
  const std::vector<Rigid3> all = TrackerPoses(truth);
  std::vector<int> post_of_frame;
  std::vector<Rigid3> used;
  for (size_t k = 0; k < all.size(); ++k) {
    const bool on = truth.kinds[k] == MultiPivotFrameKind::kPivot ||
                    truth.kinds[k] == MultiPivotFrameKind::kStill;
    post_of_frame.push_back(on ? 0 : -1);
    if (on) used.push_back(all[k]);
  }
  MultiPivotOptions options;
  options.loss.type = LossType::kTrivial;
  options.tool_frame_metric = false;
  options.tracker.accuracy_mm = 0.25;
  const MultiPivotEstimate joint =
      SolveMultiPivot(all, post_of_frame, 1, options);
  PivotEstimate one;
  one.pivot.tip = joint.tip;
  one.pivot.post = joint.posts[0];
  const Eigen::Matrix<double, 6, 6> expected =
      TrackerErrorCovariance(used, one, LossOptions{}, options.tracker);
  const Eigen::MatrixXd field = joint.covariance - joint.covariance_within;
  EXPECT_GT(expected.trace(), 0.0);
  EXPECT_LT((field - expected).norm(), 1e-9 * expected.norm());
  EXPECT_DOUBLE_EQ(joint.tracker_accuracy_mm, 0.25);
}

// A recording without a pivot (the tool carried about without turning, or
// turned while its tip travels) is refused with a message.
TEST(MultiPivot, NoEpisodeIsAnInputError) {
  std::vector<Rigid3> carried, turned;
  for (int k = 0; k < 200; ++k) {
    const double t = k / 20.0;
    carried.push_back(MakeRigid(Eigen::Matrix3d::Identity(),
                                Vec3(40.0 * std::sin(t), 30.0 * t, -1500.0)));
    const Eigen::Matrix3d rotation =
        Eigen::AngleAxisd(0.5 * std::sin(t), Vec3::UnitX()).toRotationMatrix();
    turned.push_back(MakeRigid(
        rotation, Vec3(20.0 * t, 0.0, -1500.0) - rotation * Vec3(0, 0, -150)));
  }
  DigitizationOptions options;
  for (const auto& poses : {carried, turned}) {
    try {
      DigitizeLandmarks(poses, options);
      ADD_FAILURE() << "no error";
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find("no pivot"), std::string::npos)
          << error.what();
    }
  }
}

TEST(MultiPivot, RequiredPostsMustBeFound) {
  Rng rng(22);
  const MultiPivotRecording truth =
      GenerateMultiPivotRecording(DoneWhenScenario(), &rng);
  DigitizationOptions options = OptionsFor(truth);
  options.required_posts = 3;
  try {
    DigitizeLandmarks(TrackerPoses(truth), options);
    ADD_FAILURE() << "no error";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what())
                  .find("found 4 posts in 5 pivot episodes, but 3 were"),
              std::string::npos)
        << error.what();
  }
  options.required_posts = 4;
  EXPECT_EQ(
      DigitizeLandmarks(TrackerPoses(truth), options).estimate.posts.size(),
      4u);
}

}  // namespace
}  // namespace ciscal
