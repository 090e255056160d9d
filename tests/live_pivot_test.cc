// The protocol-independent part of pivot_live (live/): composition of the
// streamed transforms, the gate, the re-estimation schedule and the stopping
// rule, on synthetic pivot poses.

#include "ciscal/live/live_pivot.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>

#include "ciscal/core/error.h"
#include "ciscal/live/transform_composer.h"
#include "ciscal/sim/random.h"
#include "ciscal/solvers/optim/robust_loss.h"

namespace ciscal {
namespace {

const Vec3 kTip(-10.0, 5.0, 150.0);
const Vec3 kPost(100.0, -50.0, 800.0);

// A tool pivoting about kPost: rotations about the tool's x and y axes
// within +-angle_deg (and about z within +-spin_deg), position noise sigma.
Rigid3 PivotPose(double angle_deg, double spin_deg, double sigma_mm, Rng* rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, sigma_mm);
  const double to_rad = M_PI / 180.0;
  // One draw per statement: the order of operands' evaluation within an
  // expression is unspecified, and compilers differ.
  const double tilt_x = unit(*rng) * angle_deg * to_rad;
  const double tilt_y = unit(*rng) * angle_deg * to_rad;
  const double spin = unit(*rng) * spin_deg * to_rad;
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(tilt_x, Vec3::UnitX()) *
                             Eigen::AngleAxisd(tilt_y, Vec3::UnitY()) *
                             Eigen::AngleAxisd(spin, Vec3::UnitZ()))
                                .toRotationMatrix();
  Rigid3 pose = Rigid3::Identity();
  pose.linear() = r;
  Vec3 noise_mm;
  for (int a = 0; a < 3; ++a) noise_mm[a] = noise(*rng);
  pose.translation() = kPost - r * kTip + noise_mm;
  return pose;
}

LivePivotOptions Options(double target_r95_mm) {
  LivePivotOptions options;
  options.method = &FindPivotMethod("robust_pose");
  options.calibration.robust.auto_scale = true;
  options.calibration.refine.loss.type = LossType::kArctan;  // the apps'
  options.target_r95_mm = target_r95_mm;
  options.gate = true;  // these tests follow the gate's decisions
  return options;
}

TEST(TransformComposerTest, ComposesTheChainAtEqualTimestamps) {
  Rng rng = TrialRng(1, 0);
  const Rigid3 stylus_to_tracker = PivotPose(30, 30, 0, &rng);
  const Rigid3 reference_to_tracker = PivotPose(30, 30, 0, &rng);
  TransformComposer composer("StylusToReferenceTransform");
  EXPECT_EQ(composer.name(), "StylusToReference");
  EXPECT_FALSE(composer.Add("StylusToTracker", 1.0, stylus_to_tracker));
  const std::optional<Rigid3> pose =
      composer.Add("ReferenceToTracker", 1.0, reference_to_tracker);
  ASSERT_TRUE(pose);
  EXPECT_TRUE(pose->isApprox(reference_to_tracker.inverse() * stylus_to_tracker,
                             1e-12));
  EXPECT_EQ(composer.ChainDescription(),
            "ReferenceToTracker^-1 * StylusToTracker");
  // Once per timestamp; a part of another timestamp does not complete it.
  EXPECT_FALSE(composer.Add("ReferenceToTracker", 1.0, reference_to_tracker));
  EXPECT_FALSE(composer.Add("StylusToTracker", 2.0, stylus_to_tracker));
  EXPECT_FALSE(composer.Add("ReferenceToTracker", 3.0, reference_to_tracker));
  // An invalid part (PLUS's placeholder) leaves its frame out.
  EXPECT_FALSE(composer.Add("StylusToTracker", 4.0, stylus_to_tracker,
                            /*valid=*/false));
  EXPECT_FALSE(composer.Add("ReferenceToTracker", 4.0, reference_to_tracker));
  EXPECT_FALSE(composer.Add("StylusToTracker", 5.0, stylus_to_tracker));
  EXPECT_FALSE(composer.Add("Unrelated", 5.0, stylus_to_tracker));
  EXPECT_TRUE(composer.Add("ReferenceToTracker", 5.0, reference_to_tracker));
}

TEST(TransformComposerTest, TheTransformItselfNeedsNoPartner) {
  TransformComposer composer("StylusToTracker");
  EXPECT_TRUE(composer.Add("StylusToTracker", 0.0, Rigid3::Identity()));
  EXPECT_FALSE(composer.Add("ReferenceToTracker", 0.5, Rigid3::Identity()));
  EXPECT_TRUE(composer.Add("StylusToTracker", 1.0, Rigid3::Identity()));
}

TEST(LivePivotTest, StopsAtTheTargetWithTheTruthInside) {
  Rng rng = TrialRng(2, 0);
  LivePivot live(Options(0.5));
  int frame = 0;
  while (!live.TargetReached() && frame < 5000) {
    live.Add(PivotPose(30, 30, 0.3, &rng), frame++);
  }
  ASSERT_TRUE(live.TargetReached()) << live.ProgressLine();
  const LiveStatus& status = live.status();
  EXPECT_LT(status.tip_r95_mm, 0.5);
  EXPECT_LT(status.post_r95_mm, 0.5);
  EXPECT_GT(status.tip_r95_mm, 0.0);
  ASSERT_TRUE(live.estimate());
  EXPECT_LT((live.estimate()->pivot.tip - kTip).norm(), 0.5);
  EXPECT_LT((live.estimate()->pivot.post - kPost).norm(), 0.5);
  EXPECT_EQ(status.estimated_frames, status.kept);
  EXPECT_TRUE(status.hint.empty()) << status.hint;
}

TEST(LivePivotTest, TargetZeroNeverStops) {
  Rng rng = TrialRng(3, 0);
  LivePivot live(Options(0.0));
  for (int k = 0; k < 400; ++k) live.Add(PivotPose(30, 30, 0.3, &rng), k);
  EXPECT_FALSE(live.TargetReached());
  EXPECT_GT(live.status().estimates, 0);
}

// Estimate sizes grow geometrically: N frames take O(log N) estimates, so
// the work is O(N), not O(N^2) as re-estimating every k frames would be.
TEST(LivePivotTest, ReestimatesGeometrically) {
  Rng rng = TrialRng(4, 0);
  LivePivotOptions options = Options(0.0);
  options.gate = false;
  LivePivot live(options);
  const int n = 3000;
  for (int k = 0; k < n; ++k) live.Add(PivotPose(30, 30, 0.3, &rng), k);
  const LiveStatus& status = live.status();
  EXPECT_EQ(status.kept, n);
  // 20, then steps of max(10, 10%): 1 + 18 steps of 10 to 200, then about
  // log(3000 / 200) / log(1.1) = 28.4 more.
  EXPECT_GE(status.estimates, 40);
  EXPECT_LE(status.estimates, 50);
  EXPECT_GT(status.estimated_frames, n / 1.1 - 1);
}

TEST(LivePivotTest, DropsStillAndTransitFrames) {
  Rng rng = TrialRng(5, 0);
  LivePivot live(Options(0.0));
  int frame = 0;
  // Pivoting frames gated as transit by the noise alone (its 99.9% radius):
  // rare, and counted below.
  for (int k = 0; k < 100; ++k) live.Add(PivotPose(30, 30, 0.3, &rng), frame++);
  const int early_transits = live.status().transit;
  EXPECT_LE(early_transits, 2);
  EXPECT_EQ(live.status().still, 0);
  ASSERT_TRUE(live.estimate()) << live.ProgressLine();
  // The tool rests: 50 copies of one pose are one kept frame.
  const Rigid3 rest = PivotPose(30, 30, 0.3, &rng);
  for (int k = 0; k < 50; ++k) {
    EXPECT_EQ(live.Add(rest, frame++),
              k == 0 ? GateDecision::kKept : GateDecision::kStill);
  }
  // Taken away: the tip leaves the post by 10 mm per frame.
  Rigid3 away = rest;
  for (int k = 1; k <= 20; ++k) {
    away.translation() = rest.translation() + Vec3(10.0 * k, 0.0, 0.0);
    EXPECT_EQ(live.Add(away, frame++), GateDecision::kTransit) << k;
  }
  const LiveStatus& status = live.status();
  EXPECT_EQ(status.still, 49);
  EXPECT_EQ(status.transit, 20 + early_transits);
  EXPECT_EQ(status.kept, 101 - early_transits);
  EXPECT_EQ(status.received, 170);
  EXPECT_EQ(live.kept_frames().back(), 100);  // the resting pose
}

// The frames before the first estimate are gated once it exists, by the
// same rule: a tool resting at the start adds one frame, not twenty.
TEST(LivePivotTest, GatesTheFramesBeforeTheFirstEstimate) {
  Rng rng = TrialRng(8, 0);
  LivePivot live(Options(0.0));
  int frame = 0;
  for (int k = 0; k < 5; ++k) live.Add(PivotPose(30, 30, 0.3, &rng), frame++);
  const Rigid3 rest = PivotPose(30, 30, 0.3, &rng);
  for (int k = 0; k < 12; ++k) {
    EXPECT_EQ(live.Add(rest, frame++), GateDecision::kKept);  // no gate yet
  }
  while (!live.estimate() && frame < 60) {
    live.Add(PivotPose(30, 30, 0.3, &rng), frame++);
  }
  ASSERT_TRUE(live.estimate()) << live.ProgressLine();
  const LiveStatus& status = live.status();
  EXPECT_EQ(frame, 20);  // the first estimate
  EXPECT_EQ(status.still, 11);
  EXPECT_EQ(status.kept + status.still + status.transit, 20);
  const std::vector<int>& kept = live.kept_frames();
  EXPECT_EQ(std::count_if(kept.begin(), kept.end(),
                          [](int f) { return f >= 5 && f < 17; }),
            1);
  // Re-run on the gated frames.
  EXPECT_EQ(status.estimates, 2);
  EXPECT_EQ(status.estimated_frames, status.kept);
}

// An hour-long stream keeps at most max_kept_frames poses, spread over the
// whole stream, and the estimate on them agrees with the one on every pose
// within its own 95% radius. (Here 40000 poses and a bound of 1000, the same
// ratio as an hour at 60 Hz with the default bound, but faster.)
TEST(LivePivotTest, MemoryStaysBoundedOnALongStream) {
  Rng rng = TrialRng(9, 0);
  LivePivotOptions options = Options(0.0);
  options.max_kept_frames = 1000;
  LivePivot live(options);
  std::vector<Rigid3> all;
  const int n = 40000;
  for (int k = 0; k < n; ++k) {
    all.push_back(PivotPose(30, 30, 0.3, &rng));
    live.Add(all.back(), k, k / 60.0);
    ASSERT_LE(live.status().kept, 1000);
  }
  const LiveStatus& status = live.status();
  EXPECT_LE(live.kept_poses().capacity(), 1000u);
  EXPECT_EQ(status.received,
            status.kept + status.still + status.transit + status.thinned);
  // Thinned at 1000, 2000, ..., 32000 poses passed: stride 64.
  EXPECT_EQ(status.stride, 64);
  EXPECT_GT(status.kept, 500);
  // Spread over the stream, in order, with their timestamps.
  EXPECT_EQ(live.kept_frames().front(), 0);
  EXPECT_GT(live.kept_frames().back(), n - 2 * 64);
  ASSERT_EQ(live.kept_timestamps_s().size(), live.kept_poses().size());
  EXPECT_EQ(live.kept_timestamps_s()[1], live.kept_frames()[1] / 60.0);
  // O(log n) estimates.
  EXPECT_LT(status.estimates, 90);
  ASSERT_TRUE(live.estimate());
  const PivotEstimate every =
      EstimatePivotFromPoses(*options.method, all, options.calibration);
  const PivotEstimate& thinned = *live.estimate();
  std::cout << "thinned to " << status.kept << " of " << n << " poses: tip "
            << (thinned.pivot.tip - every.pivot.tip).norm() << " mm, post "
            << (thinned.pivot.post - every.pivot.post).norm()
            << " mm from the estimate on all; 95% radii " << status.tip_r95_mm
            << ", " << status.post_r95_mm << " mm\n";
  EXPECT_LT((thinned.pivot.tip - every.pivot.tip).norm(), status.tip_r95_mm);
  EXPECT_LT((thinned.pivot.post - every.pivot.post).norm(), status.post_r95_mm);
  EXPECT_LT((thinned.pivot.tip - kTip).norm(), status.tip_r95_mm);
  EXPECT_LT((thinned.pivot.post - kPost).norm(), status.post_r95_mm);
}

TEST(LivePivotTest, HintsTheAxisWithTooLittleRotation) {
  Rng rng = TrialRng(6, 0);
  LivePivot live(Options(0.0));
  // Tilted about x and y, hardly spun about the tool's z axis.
  for (int k = 0; k < 60; ++k) live.Add(PivotPose(30, 1, 0.3, &rng), k);
  EXPECT_EQ(live.status().hint, "rotate more about the tool's z axis");
  EXPECT_NE(live.ProgressLine().find("rotate more about the tool's z axis"),
            std::string::npos);
}

TEST(LivePivotTest, KeepsCollectingWhileTheMethodRefuses) {
  LivePivot live(Options(0.5));
  // One orientation only: every estimate is refused (too little rotation).
  Rng rng = TrialRng(7, 0);
  const Rigid3 pose = PivotPose(30, 30, 0.0, &rng);
  for (int k = 0; k < 30; ++k) {
    Rigid3 moved = pose;
    moved.translation() += Vec3(0.01 * k, 0.0, 0.0);
    live.Add(moved, k);
  }
  EXPECT_FALSE(live.estimate());
  EXPECT_FALSE(live.status().estimate_problem.empty());
  EXPECT_FALSE(live.TargetReached());
  EXPECT_NE(live.ProgressLine().find("not yet"), std::string::npos);
}

TEST(LivePivotTest, RefusesBadOptions) {
  LivePivotOptions options = Options(-1.0);
  EXPECT_THROW(LivePivot{options}, InputError);
  options = Options(0.5);
  options.method = &FindPivotMethod("markers");
  EXPECT_THROW(LivePivot{options}, InputError);
  options = Options(0.5);
  options.max_kept_frames = 39;  // < 2 * first_estimate_frames
  EXPECT_THROW(LivePivot{options}, InputError);
}

}  // namespace
}  // namespace ciscal
