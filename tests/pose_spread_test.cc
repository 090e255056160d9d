#include "ciscal/solvers/pivot/pose_spread.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "ciscal/sim/random.h"
#include "ciscal/sim/synthetic.h"

namespace ciscal {
namespace {

double BruteRotationDeg(const std::vector<Rigid3>& poses) {
  return MeasurePoseSpreadAllPairs(poses).rotation_deg;
}

double BruteTranslationMm(const std::vector<Rigid3>& poses) {
  return MeasurePoseSpreadAllPairs(poses).translation_mm;
}

double Uniform(double a, double b, Rng* rng) {
  return std::uniform_real_distribution<double>(a, b)(*rng);
}

Vec3 UnitVector(Rng* rng) {
  std::normal_distribution<double> normal;
  return DrawZyx([&] { return normal(*rng); }).normalized();
}

using Generator = std::function<Rigid3(int i, int n, Rng* rng)>;

std::vector<Rigid3> Make(int n, uint64_t seed, const Generator& generate) {
  Rng rng(seed);
  std::vector<Rigid3> poses;
  for (int i = 0; i < n; ++i) poses.push_back(generate(i, n, &rng));
  return poses;
}

void ExpectExact(const std::vector<Rigid3>& poses, const std::string& what) {
  const PoseSpread spread = MeasurePoseSpread(poses);
  // Bit for bit: the same pair scored by the same expression; within the
  // stated tolerance below it from 179 degrees on.
  const double rotation = BruteRotationDeg(poses);
  if (rotation < kRotationSpreadExactBelowDeg) {
    EXPECT_EQ(spread.rotation_deg, rotation) << what;
  } else {
    EXPECT_LE(spread.rotation_deg, rotation) << what;
    EXPECT_GE(spread.rotation_deg, rotation - kRotationSpreadToleranceDeg)
        << what;
  }
  EXPECT_EQ(spread.translation_mm, BruteTranslationMm(poses)) << what;
}

TEST(PoseSpread, FewerThanTwoPosesHaveNoSpread) {
  EXPECT_EQ(MeasurePoseSpread({}).rotation_deg, 0.0);
  EXPECT_EQ(MeasurePoseSpread({}).translation_mm, 0.0);
  const std::vector<Rigid3> one = {MakeRigid(
      Eigen::AngleAxisd(1.0, Vec3::UnitX()).toRotationMatrix(), Vec3(1, 2, 3))};
  EXPECT_EQ(MeasurePoseSpread(one).rotation_deg, 0.0);
  EXPECT_EQ(MeasurePoseSpread(one).translation_mm, 0.0);
}

TEST(PoseSpread, KnownValues) {
  const std::vector<Rigid3> poses = {
      MakeRigid(Eigen::Matrix3d::Identity(), Vec3(0, 0, 0)),
      MakeRigid(Eigen::AngleAxisd(M_PI / 6, Vec3::UnitZ()).toRotationMatrix(),
                Vec3(3, 4, 0)),
      MakeRigid(Eigen::AngleAxisd(M_PI / 12, Vec3::UnitX()).toRotationMatrix(),
                Vec3(1, 1, 1))};
  EXPECT_DOUBLE_EQ(MaxTranslationDistanceMm(poses), 5.0);
  // Between 30 degrees about z and 15 about x: the quaternions' dot product
  // is cos(15) cos(7.5) (degrees), the angle twice its arc cosine.
  const double expected =
      2.0 * std::acos(std::cos(M_PI / 12) * std::cos(M_PI / 24)) * 180 / M_PI;
  EXPECT_NEAR(MaxRotationAngleDeg(poses), expected, 1e-6);
  EXPECT_EQ(MeasurePoseSpreadAllPairs(poses).rotation_deg,
            MaxRotationAngleDeg(poses));
}

// Random and adversarial sets, small and large enough for a deep tree.
TEST(PoseSpread, EqualsAllPairsOnRandomAndAdversarialSets) {
  const std::vector<std::pair<std::string, Generator>> cases = {
      {"uniform rotations, translations in a cube",
       [](int, int, Rng* rng) { return RandomRigid(100.0, rng); }},
      {"pivot +-30 deg about a post (PivotScenario)",
       [](int, int, Rng* rng) {
         const double about_z = Uniform(-0.5, 0.5, rng);
         const double about_x = Uniform(-0.5, 0.5, rng);
         const Eigen::Matrix3d r = (Eigen::AngleAxisd(about_x, Vec3::UnitX()) *
                                    Eigen::AngleAxisd(about_z, Vec3::UnitZ()))
                                       .toRotationMatrix();
         return MakeRigid(r, Vec3(200, 200, 200) - r * Vec3(0, 0, -150));
       }},
      {"full spin about the tool axis with a small tilt",
       [](int, int, Rng* rng) {
         const double spin = Uniform(-M_PI, M_PI, rng);
         const double tilt = Uniform(-0.3, 0.3, rng);
         const Eigen::Matrix3d r = (Eigen::AngleAxisd(tilt, Vec3::UnitX()) *
                                    Eigen::AngleAxisd(spin, Vec3::UnitZ()))
                                       .toRotationMatrix();
         return MakeRigid(r, r * Vec3(0, 0, 150));
       }},
      {"positions on a whole sphere, rotations through 180 deg",
       [](int, int, Rng* rng) {
         const Vec3 axis = UnitVector(rng);
         return MakeRigid(Eigen::AngleAxisd(M_PI, axis).toRotationMatrix(),
                          150.0 * axis);
       }},
      {"rotations just below 179 deg apart, many near the best",
       [](int i, int, Rng* rng) {
         const double side = i % 2 ? 1.0 : -1.0;
         const Vec3 axis =
             (Vec3::UnitZ() + 0.01 * UnitVector(rng)).normalized();
         const double angle =
             side * 89.4 * M_PI / 180 + Uniform(-0.005, 0.005, rng);
         return MakeRigid(Eigen::AngleAxisd(angle, axis).toRotationMatrix(),
                          Vec3::Zero());
       }},
      {"two tight clusters far apart",
       [](int i, int, Rng* rng) {
         const double side = i % 2 ? 1.0 : -1.0;
         const Vec3 shift = 1e-6 * UnitVector(rng);
         const double angle = side * 1.5 + Uniform(-1e-6, 1e-6, rng);
         return MakeRigid(
             Eigen::AngleAxisd(angle, Vec3::UnitY()).toRotationMatrix(),
             Vec3(side * 500, 0, 0) + shift);
       }},
      {"collinear, evenly spaced (many equal pairs)",
       [](int i, int n, Rng*) {
         return MakeRigid(
             Eigen::AngleAxisd(M_PI * i / n, Vec3::UnitZ()).toRotationMatrix(),
             Vec3(i, 2.0 * i, -i));
       }},
      {"a circle of positions and of rotations (every point has an antipode)",
       [](int i, int n, Rng*) {
         const double a = 2 * M_PI * i / n;
         return MakeRigid(
             Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(),
             Vec3(std::cos(a), std::sin(a), 0) * 100.0);
       }},
      {"all identical",
       [](int, int, Rng*) {
         return MakeRigid(
             Eigen::AngleAxisd(0.3, Vec3::UnitY()).toRotationMatrix(),
             Vec3(1, 2, 3));
       }},
      {"duplicates of three poses",
       [](int i, int, Rng*) {
         return MakeRigid(
             Eigen::AngleAxisd(0.4 * (i % 3), Vec3::UnitX()).toRotationMatrix(),
             Vec3(i % 3, 0, 0));
       }},
      {"coordinates near the readers' limit (1e9 mm)",
       [](int, int, Rng* rng) {
         const Vec3 translation =
             DrawZyx([&] { return Uniform(-1e9, 1e9, rng); });
         return MakeRigid(RandomRotation(rng), translation);
       }},
  };
  for (const auto& [name, generate] : cases) {
    for (int n : {2, 3, 17, 100, 1500}) {
      for (uint64_t seed : {1u, 2u}) {
        ExpectExact(Make(n, seed, generate), name + ", " + std::to_string(n) +
                                                 " poses, seed " +
                                                 std::to_string(seed));
      }
    }
  }
}

}  // namespace
}  // namespace ciscal
