// Pivot calibration from a pose recording file, as pivot_app --poses runs
// it: read, check the quality, closed form, robust pose-level refinement.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "ciscal/core/pose_io.h"
#include "ciscal/sim/synthetic.h"
#include "ciscal/solvers/estimators/pivot_pose_refine.h"
#include "ciscal/solvers/pivot/pivot_algebraic.h"
#include "ciscal/solvers/pivot/pose_quality.h"
#include "ciscal/solvers/registration/registration.h"
#include "ciscal/solvers/uncertainty/pivot_algebraic_uncertainty.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

// Source frames the tracker lost, written as Missing rows.
const std::vector<int> kLostFrames = {4, 17};

// A 40-frame recording, 30% of the frames slipped 5-20 mm off the post,
// 0.1 mm marker noise, written as an NDI CSV with two lost frames and read
// back. Returns the recording read; *truth gets the generator's truth.
PoseRecording SlippedRecording(uint64_t seed, const TempDir& dir,
                               SyntheticPivot* truth) {
  Rng rng(seed);
  PivotScenario scenario;
  scenario.num_frames = 40;
  scenario.outlier_fraction = 0.3;
  scenario.noise_sigma_mm = 0.1;
  *truth = GeneratePivotRecording(scenario, &rng);
  PoseRecording written;
  for (int k = 0; k < scenario.num_frames; ++k) {
    if (std::count(kLostFrames.begin(), kLostFrames.end(), k) > 0) {
      written.skipped.push_back({k, "State Missing"});
      continue;
    }
    // The tracker's pose: its tool definition registered to the markers.
    written.poses.push_back(
        Register(RegistrationMethod::kHorn, truth->geometry, truth->frames[k]));
    written.frame_indices.push_back(k);
  }
  const std::string path = dir.path() + "/slipped.csv";
  WritePoseCsv(path, written);
  return ReadPoseRecording(path);
}

TEST(PosePivot, RobustPoseModelRecoversThePostDespite30PercentSlippedFrames) {
  constexpr int kTrials = 20;
  int robust_covered = 0, closed_covered = 0, closed_in_robust = 0;
  int exact_rejections = 0;
  double robust_max_error = 0.0, closed_min_error = 1e9;
  double min_radius_ratio = 1e9;
  for (int trial = 0; trial < kTrials; ++trial) {
    const uint64_t seed = 7001 + trial;
    SCOPED_TRACE("seed " + std::to_string(seed));
    TempDir dir;
    SyntheticPivot truth;
    const PoseRecording rec = SlippedRecording(seed, dir, &truth);
    ASSERT_EQ(rec.poses.size(), 38u);
    const PoseQuality quality = MeasurePoseQuality(rec.poses);
    CheckPoseQuality(quality);
    ASSERT_EQ(quality.num_frames, 38);

    const PivotResult closed_form = SolvePivotAlgebraic(rec.poses);
    const PivotEstimate closed =
        AlgebraicPivotUncertainty(rec.poses, closed_form);
    RefineOptions options;
    options.loss = {LossType::kCauchy, 1.0, 1.0};
    const PivotEstimate robust =
        RefinePivotPoses(rec.poses, closed_form, options);
    ASSERT_TRUE(closed.post.valid);
    ASSERT_TRUE(robust.post.valid);

    const Vec3 robust_error = robust.pivot.post - truth.post;
    const Vec3 closed_error = closed.pivot.post - truth.post;
    robust_covered +=
        MahalanobisSquared(robust.post, robust_error) <= kChiSquare3Dof95;
    closed_covered +=
        MahalanobisSquared(closed.post, closed_error) <= kChiSquare3Dof95;
    closed_in_robust +=
        MahalanobisSquared(robust.post, closed_error) <= kChiSquare3Dof95;
    min_radius_ratio =
        std::min(min_radius_ratio, closed.post.semi_axes_95_mm.maxCoeff() /
                                       robust.post.semi_axes_95_mm.maxCoeff());
    robust_max_error = std::max(robust_max_error, robust_error.norm());
    closed_min_error = std::min(closed_min_error, closed_error.norm());
    // Rejected frames are pose indices; the recording maps them back to
    // the frames of the file, which are the generator's frame numbers.
    std::vector<int> rejected_source_frames;
    for (int k : robust.rejected_frames) {
      rejected_source_frames.push_back(rec.frame_indices[k]);
    }
    std::vector<int> expected;
    for (int k : truth.outlier_frames) {
      if (std::count(kLostFrames.begin(), kLostFrames.end(), k) == 0) {
        expected.push_back(k);
      }
    }
    exact_rejections += rejected_source_frames == expected;
  }
  std::printf(
      "30%% slipped, %d trials: true post inside the 95%% ellipsoid: robust "
      "pose model %d, closed form %d; closed-form post inside the robust "
      "ellipsoid %d; closed/robust 95%% radius at least %.1f; largest robust "
      "post error %.3f mm, smallest closed-form error %.3f mm; slipped frames "
      "exactly rejected in %d\n",
      kTrials, robust_covered, closed_covered, closed_in_robust,
      min_radius_ratio, robust_max_error, closed_min_error, exact_rejections);
  // Measured (seeds 7001..7020): robust 18 of 20 inside its own 95%
  // ellipsoid, its post error at most 0.33 mm, every slipped frame rejected
  // exactly. The closed form misses by 0.76 mm or more, outside the robust
  // ellipsoid in all 20 trials. Its own ellipsoid does hold the truth (19 of
  // 20), but only because the slipped frames inflate the noise level it
  // estimates from the residuals: it is at least 8 times wider, an
  // uncertainty that says little.
  EXPECT_GE(robust_covered, 17);
  EXPECT_GE(exact_rejections, 18);
  EXPECT_LE(closed_in_robust, 1);
  EXPECT_GT(closed_min_error, robust_max_error);
  EXPECT_GT(min_radius_ratio, 4.0);
}

}  // namespace
}  // namespace ciscal
