// The marker model of landmark digitizing: one tip and
// every post from the raw markers
// (ciscal/solvers/digitization/multi_pivot_markers.h) on seeded synthetic
// landmark-digitizing sessions (ciscal/sim/synthetic_multi_pivot.h), against
// the single-post marker model on one episode, and the coverage of its
// correlation-aware regions.

#include "ciscal/solvers/digitization/multi_pivot_markers.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "ciscal/core/error.h"
#include "ciscal/sim/random.h"
#include "ciscal/sim/synthetic_multi_pivot.h"
#include "ciscal/solvers/digitization/landmark_digitization.h"
#include "ciscal/solvers/estimators/pivot_joint.h"
#include "ciscal/solvers/pivot/pivot_algebraic.h"
#include "ciscal/solvers/pivot/probe_poses.h"
#include "ciscal/solvers/registration/registration.h"
#include "ciscal/solvers/uncertainty/tool_frame.h"
#include "tests/multi_pivot_support.h"

namespace ciscal {
namespace {

// The true episodes' posts per frame (-1 outside them).
std::vector<int> TruePostOfFrame(const MultiPivotRecording& recording) {
  std::vector<int> post;
  for (int e : recording.episode_of_frame) {
    post.push_back(e < 0 ? -1 : recording.episodes[e].post);
  }
  return post;
}

// The Done-when, as tests/multi_pivot_test.cc asks it of the pose
// model, with the single-post robust marker model on one episode's markers
// as the baseline; and every episode found and put on its post.
TEST(MultiPivotMarkers, JointTipBeatsTheBestSingleEpisode) {
  ExpectJointTipBeatsTheBestSingleEpisode(60, 1302, DigitizationModel::kMarkers,
                                          "marker model, ");
}
TEST(MultiPivotMarkers, NinetyFivePercentRegionsCover) {
  ExpectRegionsCover(200, 1303, DigitizationModel::kMarkers, "marker model, ");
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
