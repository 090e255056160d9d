#include "ciscal/sim/synthetic.h"

#include <gtest/gtest.h>

namespace ciscal {
namespace {

TEST(Synthetic, SameSeedSameData) {
  Rng a(99), b(99);
  PivotScenario scenario;
  scenario.noise_sigma_mm = 0.3;
  const SyntheticPivot ra = GeneratePivotRecording(scenario, &a);
  const SyntheticPivot rb = GeneratePivotRecording(scenario, &b);
  for (size_t k = 0; k < ra.frames.size(); ++k) {
    EXPECT_EQ(ra.frames[k].points(), rb.frames[k].points());
  }
}

TEST(Synthetic, PivotRecordingIsConsistent) {
  Rng rng(1);
  PivotScenario scenario;
  scenario.outlier_fraction = 0.25;
  const SyntheticPivot rec = GeneratePivotRecording(scenario, &rng);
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

namespace ciscal {
namespace {

TEST(Synthetic, NoiseModelsOffDrawTheSameAsBefore) {
  // MeasureMarkers with every model off is AddNoise, draw for draw.
  Rng a(5), b(5);
  const PointCloud truth = RandomPoints(10, 50.0, &a);
  RandomPoints(10, 50.0, &b);
  EXPECT_EQ(
      MeasureMarkers(truth, 0.4, MarkerNoiseModel{}, nullptr, &a).points(),
      AddNoise(truth, 0.4, &b).points());
}

TEST(Synthetic, AnisotropicNoiseHasThePerAxisSigma) {
  Rng rng(6);
  MarkerNoiseModel model;
  model.axis_sigma_mm = Vec3(0.0, 0.3, 1.2);
  const PointCloud zero(Eigen::Matrix3Xd::Zero(3, 40000));
  const Eigen::Matrix3Xd noisy =
      MeasureMarkers(zero, 0.4, model, nullptr, &rng).points();
  const Vec3 expected = CombinedSigma(0.4, model);
  EXPECT_NEAR(expected.z(), std::sqrt(0.16 + 1.44), 1e-12);
  for (int a = 0; a < 3; ++a) {
    const double sigma = std::sqrt(noisy.row(a).squaredNorm() / noisy.cols());
    EXPECT_NEAR(sigma, expected[a], 0.02 * expected[a]);
  }
}

TEST(Synthetic, GlitchesMoveSingleMarkersByTheRequestedDistance) {
  Rng rng(7);
  PivotScenario scenario;
  scenario.num_frames = 200;
  scenario.noise.glitch_fraction = 0.1;
  const SyntheticPivot rec = GeneratePivotRecording(scenario, &rng);
  int glitched = 0;
  for (size_t k = 0; k < rec.frames.size(); ++k) {
    const Eigen::Matrix3Xd truth =
        rec.geometry.Transformed(rec.poses[k]).points();
    for (int j = 0; j < truth.cols(); ++j) {
      const double miss = (rec.frames[k].point(j) - truth.col(j)).norm();
      if (miss < 1e-9) continue;
      ++glitched;
      EXPECT_GE(miss, scenario.noise.glitch_min_mm - 1e-9);
      EXPECT_LE(miss, scenario.noise.glitch_max_mm + 1e-9);
    }
  }
  EXPECT_EQ(glitched, rec.num_glitches);
  // 1200 measurements at 10%: 120 expected, sd about 10.
  EXPECT_GT(glitched, 80);
  EXPECT_LT(glitched, 160);
}

TEST(Synthetic, FieldDistortionIsSmoothAndZeroAtItsCentre) {
  Rng rng(8);
  const PolynomialDistortion field =
      RandomFieldDistortion(0.01, 200.0, Vec3(10, 20, 30), &rng);
  EXPECT_EQ(field.Displacement(Vec3(10, 20, 30)), Vec3::Zero());
  // Nearby points move nearly alike (a bias, not noise); far ones more.
  const Vec3 x(150, 50, 60);
  EXPECT_LT(
      (field.Displacement(x) - field.Displacement(x + Vec3(1, 0, 0))).norm(),
      0.01 * field.Displacement(x).norm() + 1e-3);
  EXPECT_GT(field.Displacement(Vec3(400, 20, 30)).norm(),
            field.Displacement(Vec3(50, 20, 30)).norm());
  // A recording carries the field it applied.
  PivotScenario scenario;
  scenario.noise.distortion = 0.01;
  const SyntheticPivot rec = GeneratePivotRecording(scenario, &rng);
  const Vec3 truth = rec.poses[0] * rec.geometry.point(0);
  EXPECT_LT(
      (rec.frames[0].point(0) - (truth + rec.distortion.Displacement(truth)))
          .norm(),
      1e-12);
  EXPECT_GT(rec.distortion.Displacement(truth).norm(), 0.0);
}

TEST(Synthetic, FieldDistortionIsTheQuadraticFieldOfItsDefinition) {
  // d(x) = strength * scale * Q [u_x^2, u_y^2, u_z^2, u_x u_y, u_y u_z,
  // u_z u_x, u_x, u_y, u_z], u = (x - centre) / scale, Q standard normal.
  constexpr double kStrength = 0.02, kScale = 150.0;
  const Vec3 centre(10, -20, 30);
  Rng rng(81), same(81);
  const PolynomialDistortion field =
      RandomFieldDistortion(kStrength, kScale, centre, &rng);
  Eigen::Matrix<double, 3, 9> q;
  std::normal_distribution<double> normal;
  for (int i = 0; i < q.size(); ++i) q.data()[i] = normal(same);
  for (const Vec3& x : {Vec3(100, 50, -60), Vec3(-300, 0, 10), centre}) {
    const Vec3 u = (x - centre) / kScale;
    Eigen::Matrix<double, 9, 1> basis;
    basis << u.x() * u.x(), u.y() * u.y(), u.z() * u.z(), u.x() * u.y(),
        u.y() * u.z(), u.z() * u.x(), u.x(), u.y(), u.z();
    const Vec3 expected = kStrength * kScale * (q * basis);
    EXPECT_LT((field.Displacement(x) - expected).norm(),
              1e-12 * (1.0 + expected.norm()));
  }
  EXPECT_EQ(rng(), same());  // both drew the same 27 numbers
}

TEST(Synthetic, RegistrationProblemIsConsistent) {
  Rng rng(9);
  RegistrationScenario scenario;
  scenario.num_points = 7;
  scenario.target_distance_mm = 120.0;
  const RegistrationProblem problem =
      GenerateRegistrationProblem(scenario, &rng);
  ASSERT_EQ(problem.model.size(), 7);
  EXPECT_LT(ComparePoints(problem.model.Transformed(problem.truth).points(),
                          problem.measured.points())
                .max,
            1e-12);
  EXPECT_NEAR((problem.target - problem.model.Centroid()).norm(), 120.0, 1e-9);
}

}  // namespace
}  // namespace ciscal
