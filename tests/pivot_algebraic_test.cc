#include "ciscal/solvers/pivot/pivot_algebraic.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ciscal/core/error.h"
#include "ciscal/pa1/pa1_pipeline.h"
#include "ciscal/sim/synthetic.h"
#include "ciscal/solvers/pivot/pose_spread.h"
#include "ciscal/solvers/pivot/probe_poses.h"

namespace ciscal {
namespace {

using testing::HasSubstr;

TEST(PivotAlgebraic, RecoversTipAndPostFromExactPoses) {
  Rng rng(5);
  const SyntheticPivot rec = GeneratePivotRecording(PivotScenario{}, &rng);
  const PivotResult result = SolvePivotAlgebraic(rec.poses);
  EXPECT_LT((result.tip - rec.tip).norm(), 1e-9);
  EXPECT_LT((result.post - rec.post).norm(), 1e-9);
  EXPECT_LT(result.rms_mm, 1e-9);
  EXPECT_EQ(result.frame_residuals_mm.size(), rec.poses.size());
  EXPECT_GT(result.rotation_spread_deg, 15.0);
}

TEST(PivotAlgebraic, RecoversPostFromNoisyMarkers) {
  Rng rng(6);
  PivotScenario scenario;
  scenario.noise_sigma_mm = 0.1;
  scenario.num_frames = 50;
  const SyntheticPivot rec = GeneratePivotRecording(scenario, &rng);
  const PivotResult result =
      CalibrateMarkerPivot(rec.frames, RegistrationMethod::kHorn);
  EXPECT_LT((result.post - rec.post).norm(), 0.3);
  // The tip is in the estimator's probe frame (first frame's centroid):
  // mapping it through the first true pose must land on the post.
  const ProbePoses probe =
      EstimateProbePoses(rec.frames, RegistrationMethod::kHorn);
  EXPECT_LT((probe.poses[3] * result.tip - rec.post).norm(), 0.5);
  EXPECT_GT(result.rms_mm, 0.0);
}

TEST(PivotAlgebraic, RefusesTooFewFrames) {
  Rng rng(7);
  PivotScenario scenario;
  scenario.num_frames = 2;
  const SyntheticPivot rec = GeneratePivotRecording(scenario, &rng);
  EXPECT_THAT([&] { SolvePivotAlgebraic(rec.poses); },
              testing::ThrowsMessage<InputError>(
                  HasSubstr("at least 3 frames, got 2")));
}

TEST(PivotAlgebraic, RefusesTooLittleRotationSayingHowMuch) {
  Rng rng(8);
  PivotScenario scenario;
  scenario.pivot_angle_deg = 2.0;
  const SyntheticPivot rec = GeneratePivotRecording(scenario, &rng);
  const double spread = MaxRotationAngleDeg(rec.poses);
  ASSERT_LT(spread, 15.0);
  EXPECT_THAT([&] { SolvePivotAlgebraic(rec.poses); },
              testing::ThrowsMessage<InputError>(testing::AllOf(
                  HasSubstr("too little rotation"), HasSubstr("15.0"))));
  // Allowed when the limit is lowered.
  PivotOptions options;
  options.min_rotation_deg = 0.5;
  EXPECT_NO_THROW(SolvePivotAlgebraic(rec.poses, options));
}

TEST(PivotAlgebraic, RefusesRotationAboutOneAxis) {
  std::vector<Rigid3> poses;
  const Vec3 tip(0, 0, -100), post(10, 20, 30);
  for (int k = 0; k < 10; ++k) {
    const Eigen::Matrix3d r =
        Eigen::AngleAxisd(0.2 * k, Vec3::UnitX()).toRotationMatrix();
    poses.push_back(MakeRigid(r, post - r * tip));
  }
  EXPECT_THAT([&] { SolvePivotAlgebraic(poses); },
              testing::ThrowsMessage<InputError>(HasSubstr("one axis")));
}

TEST(PivotAlgebraic, RotationSpreadOfKnownAngles) {
  std::vector<Rigid3> poses;
  for (double deg : {-10.0, 5.0, 20.0}) {
    poses.push_back(MakeRigid(
        Eigen::AngleAxisd(deg * M_PI / 180, Vec3::UnitY()).toRotationMatrix(),
        Vec3::Zero()));
  }
  EXPECT_NEAR(MaxRotationAngleDeg(poses), 30.0, 1e-9);
}

}  // namespace
}  // namespace ciscal
