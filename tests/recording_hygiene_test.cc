// Recording hygiene: static and transit frames, frame lists as ranges.

#include "ciscal/solvers/pivot/recording_hygiene.h"

#include <gtest/gtest.h>

#include <random>

#include "ciscal/core/error.h"
#include "ciscal/core/pose_io.h"
#include "ciscal/sim/random.h"
#include "ciscal/sim/synthetic.h"
#include "ciscal/solvers/estimators/pivot_robust.h"
#include "ciscal/solvers/pivot/pivot_consensus.h"
#include "ciscal/solvers/uncertainty/tracker_error_model.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

std::vector<int> Range(int first, int last) {
  std::vector<int> frames;
  for (int k = first; k <= last; ++k) frames.push_back(k);
  return frames;
}

TEST(FormatFrameRanges, CountAndRanges) {
  EXPECT_EQ(FormatFrameRanges({}), "0");
  EXPECT_EQ(FormatFrameRanges({7}), "1: 7");
  std::vector<int> frames = {420, 421};
  for (int k : Range(489, 523)) frames.push_back(k);
  frames.push_back(600);
  for (int k : Range(721, 734)) frames.push_back(k);
  EXPECT_EQ(FormatFrameRanges(frames), "52: 420-421, 489-523, 600, 721-734");
}

// A pivot about the post at the origin with the tip 150 mm from the tool
// origin: 5 frames bringing the tool in (tip travelling towards the post),
// 40 frames pivoting, 10 frames resting with 0.01 mm of jitter.
TEST(CheckRecordingHygiene, FindsTheTransitAndTheStaticTail) {
  const Vec3 tip(0, 0, -150);
  Rng rng(3);
  std::normal_distribution<double> jitter(0.0, 0.01);
  std::vector<Rigid3> poses;
  auto pose_at = [&](double tilt_x, double tilt_y, const Vec3& tip_at) {
    const Eigen::Matrix3d rotation = (Eigen::AngleAxisd(tilt_x, Vec3::UnitX()) *
                                      Eigen::AngleAxisd(tilt_y, Vec3::UnitY()))
                                         .toRotationMatrix();
    return MakeRigid(rotation, tip_at - rotation * tip);
  };
  for (int k = 0; k < 5; ++k) {
    poses.push_back(pose_at(0.0, 0.0, Vec3(0, 0, 10.0 * (5 - k))));
  }
  for (int k = 0; k < 40; ++k) {
    poses.push_back(pose_at(0.3 * std::sin(0.3 * k), 0.3 * std::cos(0.2 * k),
                            DrawZyx([&] { return jitter(rng); })));
  }
  const Rigid3 rest = poses.back();
  for (int k = 0; k < 10; ++k) {
    poses.push_back(MakeRigid(rest.linear(), rest.translation() + DrawZyx([&] {
                                               return jitter(rng);
                                             })));
  }
  const RecordingHygiene hygiene = CheckRecordingHygiene(
      poses, tip, Vec3::Zero(), /*noise_sigma_mm=*/0.05, /*off_post_mm=*/1.0);
  EXPECT_EQ(hygiene.transit_frames, Range(0, 4));
  EXPECT_EQ(hygiene.static_frames, Range(45, 54));  // after frame 44's pose
  EXPECT_DOUBLE_EQ(hygiene.gate_mm, 0.05);

  // A gate far above the motion makes everything static; too few frames at
  // rest for the run length finds none.
  HygieneOptions wide;
  wide.gate_sigmas = 1e6;
  EXPECT_EQ(CheckRecordingHygiene(poses, tip, Vec3::Zero(), 0.05, 1.0, wide)
                .static_frames.size(),
            poses.size() - 1);
  HygieneOptions long_runs;
  long_runs.min_static_run = 20;
  EXPECT_TRUE(
      CheckRecordingHygiene(poses, tip, Vec3::Zero(), 0.05, 1.0, long_runs)
          .static_frames.empty());
  EXPECT_THROW(CheckRecordingHygiene(poses, tip, Vec3::Zero(), 0.0, 1.0),
               InputError);
  long_runs.min_static_run = 1;
  EXPECT_THROW(
      CheckRecordingHygiene(poses, tip, Vec3::Zero(), 0.05, 1.0, long_runs),
      InputError);
}

TEST(CheckRecordingHygiene, RealRecordingHasAStaticTail) {
  const std::string dir = RealPivotRecordingDir();
  if (dir.empty()) GTEST_SKIP() << "no shared real recording";
  const PoseRecording recording = ReadPoseRecording(dir);
  RobustPivotOptions options;  // as pivot_app runs it: told the tracker
  options.tracker.accuracy_mm = TrackerAccuracyMm("polaris_spectra");
  const RobustPivotEstimate robust =
      EstimatePivotRobustFromPoses(recording.poses, options);
  // Gated by the noise at the tip, |F_k tip - post| (apps/pivot_report.cc),
  // not by the default's tool-frame-weighted residual.
  const NoiseScale noise = EstimatePoseNoise(
      recording.poses, robust.estimate.pivot.tip, robust.estimate.pivot.post);
  const RecordingHygiene hygiene = CheckRecordingHygiene(
      recording.poses, robust.estimate.pivot.tip, robust.estimate.pivot.post,
      noise.sigma_mm, noise.Radius(0.999));
  std::printf("real recording: gate %.2f mm, static %s, transit %s\n",
              hygiene.gate_mm, FormatFrameRanges(hygiene.static_frames).c_str(),
              FormatFrameRanges(hygiene.transit_frames).c_str());
  // The tool rests from about frame 1115; the pivoting itself
  // moves 2-20 mm a frame and is not static.
  const std::vector<int>& frames = hygiene.static_frames;
  for (int k : Range(1131, 1150)) {
    EXPECT_TRUE(std::binary_search(frames.begin(), frames.end(), k)) << k;
  }
  EXPECT_LT(frames.size(), 60u);
  EXPECT_TRUE(hygiene.transit_frames.empty());  // it starts on the post
}

}  // namespace
}  // namespace ciscal
