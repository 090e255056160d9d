#include "core/synthetic.h"

#include <gtest/gtest.h>

namespace ciscal {
namespace {

TEST(Synthetic, SameSeedSameData) {
  Rng a(99), b(99);
  PivotScenario scenario;
  scenario.noise_sigma_mm = 0.3;
  const PivotRecording ra = GeneratePivotRecording(scenario, &a);
  const PivotRecording rb = GeneratePivotRecording(scenario, &b);
  for (size_t k = 0; k < ra.frames.size(); ++k) {
    EXPECT_EQ(ra.frames[k].points(), rb.frames[k].points());
  }
}

TEST(Synthetic, PivotRecordingIsConsistent) {
  Rng rng(1);
  PivotScenario scenario;
  scenario.outlier_fraction = 0.25;
  const PivotRecording rec = GeneratePivotRecording(scenario, &rng);
  ASSERT_EQ(rec.frames.size(), 12u);
  EXPECT_EQ(rec.outlier_frames.size(), 3u);
  for (size_t k = 0; k < rec.poses.size(); ++k) {
    const double miss = (rec.poses[k] * rec.tip - rec.post).norm();
    const bool outlier =
        std::count(rec.outlier_frames.begin(), rec.outlier_frames.end(), k);
    if (outlier) {
      EXPECT_GE(miss, scenario.slip_min_mm - 1e-9);
      EXPECT_LE(miss, scenario.slip_max_mm + 1e-9);
    } else {
      EXPECT_LT(miss, 1e-9);
    }
    // Noise-free frames are the geometry moved by the pose.
    EXPECT_LT((rec.frames[k].points() -
               rec.geometry.Transformed(rec.poses[k]).points())
                  .norm(),
              1e-9);
  }
}

TEST(Synthetic, NoiseHasTheRequestedSigma) {
  Rng rng(2);
  const PointCloud zero(Eigen::Matrix3Xd::Zero(3, 20000));
  const PointCloud noisy = AddNoise(zero, 0.5, &rng);
  const double sigma =
      std::sqrt(noisy.points().squaredNorm() / noisy.points().size());
  EXPECT_NEAR(sigma, 0.5, 0.01);
}

TEST(Synthetic, RandomRotationIsARotation) {
  Rng rng(3);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Matrix3d r = RandomRotation(&rng);
    EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  }
}

}  // namespace
}  // namespace ciscal
