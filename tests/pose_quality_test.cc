#include "ciscal/solvers/pivot/pose_quality.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ciscal/core/error.h"
#include "ciscal/sim/synthetic.h"
#include "ciscal/solvers/pivot/pivot_algebraic.h"
#include "ciscal/solvers/pivot/pose_spread.h"

namespace ciscal {
namespace {

using testing::AllOf;
using testing::HasSubstr;
using testing::ThrowsMessage;

SyntheticPivot Pivot(double angle_deg, uint64_t seed) {
  Rng rng(seed);
  PivotScenario scenario;
  scenario.pivot_angle_deg = angle_deg;
  scenario.num_frames = 20;
  return GeneratePivotRecording(scenario, &rng);
}

TEST(PoseQuality, MeasuresRotationAndTranslationSpread) {
  const SyntheticPivot rec = Pivot(30.0, 1);
  const PoseQuality quality = MeasurePoseQuality(rec.poses);
  EXPECT_EQ(quality.num_frames, 20);
  EXPECT_DOUBLE_EQ(quality.rotation_spread_deg, MaxRotationAngleDeg(rec.poses));
  // Every pose puts the tip on the post, F_k tip = R_k tip + x_k = post, so
  // two frames' translations differ by (R_j - R_i) tip.
  double largest = 0.0;
  for (const Rigid3& a : rec.poses) {
    for (const Rigid3& b : rec.poses) {
      largest = std::max(largest, ((b.linear() - a.linear()) * rec.tip).norm());
    }
  }
  EXPECT_GT(quality.translation_spread_mm, 10.0);
  EXPECT_NEAR(quality.translation_spread_mm, largest, 1e-9);
}

TEST(PoseQuality, TranslationSpreadIsTheLargestDistanceBetweenTwoPoses) {
  const Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  const std::vector<Rigid3> poses = {MakeRigid(r, Vec3(0, 0, 0)),
                                     MakeRigid(r, Vec3(3, 4, 0)),
                                     MakeRigid(r, Vec3(1, 1, 1))};
  EXPECT_DOUBLE_EQ(MeasurePoseQuality(poses).translation_spread_mm, 5.0);
}

TEST(PoseQuality, RefusesTooLittleRotationSayingWhatWasMeasured) {
  const SyntheticPivot rec = Pivot(3.0, 2);
  const double spread = MaxRotationAngleDeg(rec.poses);
  ASSERT_LT(spread, 15.0);
  char measured[64];
  std::snprintf(measured, sizeof(measured), "turned through %.2f degrees",
                spread);
  EXPECT_THAT([&] { CheckPoseQuality(MeasurePoseQuality(rec.poses)); },
              ThrowsMessage<InputError>(
                  AllOf(HasSubstr("too little rotation ("), HasSubstr(measured),
                        HasSubstr("at least 15.0 are needed"),
                        HasSubstr("pivot the tool further"))));
  // Lowering the limit below the measured spread accepts the recording.
  PoseQualityOptions options;
  options.pivot.min_rotation_deg = spread - 0.01;
  EXPECT_NEAR(MeasurePoseQuality(rec.poses).rotation_spread_deg, spread, 1e-12);
  EXPECT_NO_THROW(CheckPoseQuality(MeasurePoseQuality(rec.poses), options));
  options.pivot.min_rotation_deg = spread + 0.01;
  EXPECT_THROW(CheckPoseQuality(MeasurePoseQuality(rec.poses), options),
               InputError);
}

TEST(PoseQuality, RefusesPosesThatBarelyMoved) {
  // Turning about the tool's own origin: plenty of rotation, no motion.
  const SyntheticPivot rec = Pivot(30.0, 3);
  std::vector<Rigid3> poses;
  for (const Rigid3& pose : rec.poses) {
    poses.push_back(MakeRigid(pose.linear(), Vec3(5, 5, 5)));
  }
  EXPECT_THAT([&] { CheckPoseQuality(MeasurePoseQuality(poses)); },
              ThrowsMessage<InputError>(AllOf(
                  HasSubstr("the poses barely moved"),
                  HasSubstr("origin moved 0.00 mm at most, at least 2.0 are "
                            "needed"),
                  HasSubstr("wrong transform"))));
  PoseQualityOptions options;
  options.min_translation_mm = 0.0;
  EXPECT_NO_THROW(CheckPoseQuality(MeasurePoseQuality(poses), options));
}

TEST(PoseQuality, StaticRecordingFailsBothChecks) {
  Rng rng(4);
  const Rigid3 still = RandomRigid(100.0, &rng);
  const std::vector<Rigid3> poses(10, still);
  EXPECT_THAT([&] { CheckPoseQuality(MeasurePoseQuality(poses)); },
              ThrowsMessage<InputError>(
                  HasSubstr("too little rotation and motion (the tool turned "
                            "through 0.00 degrees")));
}

TEST(PoseQuality, RefusesInvalidThresholds) {
  const PoseQuality quality = MeasurePoseQuality(Pivot(30.0, 6).poses);
  PoseQualityOptions options;
  options.pivot.min_rotation_deg = -5.0;
  EXPECT_THAT([&] { CheckPoseQuality(quality, options); },
              ThrowsMessage<InputError>(HasSubstr("between 0 and 180")));
  options = {};
  options.min_translation_mm = -1.0;
  EXPECT_THAT([&] { CheckPoseQuality(quality, options); },
              ThrowsMessage<InputError>(HasSubstr("minimum translation")));
}

TEST(PoseQuality, RefusesTooFewFrames) {
  const SyntheticPivot rec = Pivot(30.0, 5);
  const std::vector<Rigid3> two(rec.poses.begin(), rec.poses.begin() + 2);
  EXPECT_THAT([&] { CheckPoseQuality(MeasurePoseQuality(two)); },
              ThrowsMessage<InputError>(
                  HasSubstr("needs at least 3 frames, the recording has 2")));
}

}  // namespace
}  // namespace ciscal
