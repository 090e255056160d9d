// The realistic pivot recordings: slipped runs,
// transit, static tail, correlated orientation error, tracker error field.

#include "ciscal/sim/synthetic_realistic.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ciscal {
namespace {

// Runs of consecutive frames in an ascending list.
std::vector<int> RunLengths(const std::vector<int>& frames) {
  std::vector<int> runs;
  for (size_t i = 0; i < frames.size(); ++i) {
    if (i == 0 || frames[i] != frames[i - 1] + 1) runs.push_back(0);
    ++runs.back();
  }
  return runs;
}

TEST(RealisticPivotRecording, SlipsInRunsAfterTheTransitAndEndsStill) {
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Rng rng(seed);
    RealisticPivotScenario s;
    s.slipped_fraction = 0.2;
    s.transit_frames = 15;
    s.static_tail_frames = 25;
    const RealisticPivotRecording r = GenerateRealisticPivotRecording(s, &rng);
    const SyntheticPivot& rec = r.recording;
    ASSERT_EQ(rec.frames.size(), 325u);
    ASSERT_EQ(r.transit_frames.size(), 15u);
    EXPECT_EQ(r.transit_frames.back(), 14);
    EXPECT_GE(r.slipped_frames.front(), 15);
    EXPECT_LT(r.slipped_frames.back(), 300);
    EXPECT_NEAR(r.slipped_frames.size(), 0.2 * 285, 4.0);
    for (int run : RunLengths(r.slipped_frames)) {
      EXPECT_GE(run, 3);
      EXPECT_LE(run, 30);
    }
    EXPECT_EQ(rec.outlier_frames.size(),
              r.transit_frames.size() + r.slipped_frames.size());
    // Inliers put the tip on the post; slipped and transit frames do not.
    for (int k = 0; k < 300; ++k) {
      const double off = (rec.poses[k] * rec.tip - rec.post).norm();
      const bool outlier = std::binary_search(rec.outlier_frames.begin(),
                                              rec.outlier_frames.end(), k);
      if (!outlier) EXPECT_LT(off, 1e-9);
      if (outlier) EXPECT_GT(off, 0.0);
    }
    ASSERT_EQ(r.static_frames.size(), 25u);
    EXPECT_TRUE(rec.poses[324].isApprox(rec.poses[299]));
  }
}

TEST(RealisticPivotRecording, OrientationErrorIsCorrelatedInTime) {
  Rng rng(4);
  RealisticPivotScenario s;
  s.noise_sigma_mm = 0.0;
  s.orientation_error_deg = 0.1;
  s.num_frames = 2000;
  const SyntheticPivot rec = GenerateRealisticPivotRecording(s, &rng).recording;
  // The markers' centroid stays put (rotation about it); the first marker
  // moves by the error's rotation: its displacement's lag-1 and lag-20
  // autocorrelations are about exp(-1/20) = 0.95 and exp(-1) = 0.37.
  std::vector<Vec3> d;
  for (size_t k = 0; k < rec.frames.size(); ++k) {
    const PointCloud truth = rec.geometry.Transformed(rec.poses[k]);
    EXPECT_LT((rec.frames[k].Centroid() - truth.Centroid()).norm(), 1e-9);
    d.push_back(rec.frames[k].point(0) - truth.point(0));
  }
  auto acf = [&](int lag) {
    double num = 0.0, den = 0.0;
    for (size_t k = 0; k + lag < d.size(); ++k) num += d[k].dot(d[k + lag]);
    for (const Vec3& v : d) den += v.squaredNorm();
    return num / den;
  };
  EXPECT_NEAR(acf(1), std::exp(-1.0 / 20), 0.03);
  EXPECT_NEAR(acf(20), std::exp(-1.0), 0.15);
}

TEST(SmoothErrorField, HasTheStatedRmsAndIsSmooth) {
  double sum2 = 0.0, diff2 = 0.0;
  constexpr int kFields = 200;
  for (int f = 0; f < kFields; ++f) {
    Rng rng(100 + f);
    const SmoothErrorField field =
        RandomSmoothErrorField(0.25, 200.0, 256, &rng);
    const Vec3 x(10.0 * f, -5.0 * f, 3.0 * f);
    const Vec3 e = field.Displacement(x);
    sum2 += e.squaredNorm();
    // 20 mm away the field has barely changed: 1 - exp(-0.005) of its
    // variance, times 2.
    diff2 += (field.Displacement(x + Vec3(20.0, 0.0, 0.0)) - e).squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(sum2 / kFields), 0.25, 0.03);
  EXPECT_LT(diff2 / sum2, 0.03);
}

TEST(RealisticPivotRecording, SameSeedSameRecording) {
  RealisticPivotScenario s;
  s.slipped_fraction = 0.3;
  s.field_accuracy_mm = 0.25;
  s.orientation_error_deg = 0.05;
  Rng a(9), b(9);
  const SyntheticPivot ra = GenerateRealisticPivotRecording(s, &a).recording;
  const SyntheticPivot rb = GenerateRealisticPivotRecording(s, &b).recording;
  ASSERT_EQ(ra.frames.size(), rb.frames.size());
  for (size_t k = 0; k < ra.frames.size(); ++k) {
    EXPECT_EQ(ra.frames[k].points(), rb.frames[k].points());
  }
}

}  // namespace
}  // namespace ciscal
