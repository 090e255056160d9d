#include "ciscal/solvers/registration/registration_refine.h"

#include <ceres/manifold.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>

#include "ciscal/core/error.h"
#include "ciscal/sim/synthetic.h"
#include "ciscal/solvers/registration/horn_registration.h"
#include "ciscal/solvers/registration/registration_error_term.h"
#include "tests/jacobian_check.h"

namespace ciscal {
namespace {

using testing::HasSubstr;

double RelativeDifference(const Rigid3& a, const Rigid3& b) {
  return (a.matrix() - b.matrix()).norm() / b.matrix().norm();
}

double RotationErrorRad(const Rigid3& a, const Rigid3& b) {
  return Eigen::AngleAxisd(a.linear() * b.linear().transpose()).angle();
}

// Horn's optimum moved by a few degrees and millimetres, so that the
// refinement has to travel back to it.
Rigid3 Perturbed(const Rigid3& transform) {
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(5.0 * M_PI / 180.0, Vec3(1.0, 2.0, 3.0).normalized())
          .toRotationMatrix();
  return MakeRigid(turn * transform.linear(),
                   transform.translation() + Vec3(3.0, -2.0, 1.0));
}

struct Correspondences {
  PointCloud from;
  PointCloud to;
  Rigid3 truth;
};

Correspondences MakeCorrespondences(uint64_t seed, double sigma_mm) {
  Rng rng(seed);
  Correspondences c;
  c.from = RandomPoints(8, 100.0, &rng);
  c.truth = RandomRigid(500.0, &rng);
  c.to = AddNoise(c.from.Transformed(c.truth), sigma_mm, &rng);
  return c;
}

TEST(RegistrationRefine, LeastSquaresConvergesToHornsOptimum) {
  for (uint64_t seed : {1, 2, 3, 4, 5}) {
    SCOPED_TRACE(seed);
    const Correspondences c = MakeCorrespondences(seed, 0.5);
    const Rigid3 horn = RegisterHorn(c.from, c.to);
    const RegistrationRefinement refined =
        RefineRegistration(c.from, c.to, Perturbed(horn));
    ASSERT_TRUE(refined.solver.usable) << refined.solver.report;
    EXPECT_GT(refined.solver.iterations, 0);
    EXPECT_LT(refined.solver.final_cost, refined.solver.initial_cost);
    EXPECT_LT(RelativeDifference(refined.transform, horn), 1e-9);
    EXPECT_TRUE(refined.rejected_points.empty());
    // Equal weights do not move the optimum either.
    PointNoise equal;
    equal.weights.assign(c.from.size(), 4.0);
    EXPECT_LT(RelativeDifference(
                  RefineRegistration(c.from, c.to, Perturbed(horn), {}, equal)
                      .transform,
                  horn),
              1e-9);
  }
}

TEST(RegistrationRefine, RobustLossRejectsAMisplacedPoint) {
  Correspondences c = MakeCorrespondences(11, 0.1);
  Eigen::Matrix3Xd moved = c.to.points();
  moved.col(3) += Vec3(10.0, -5.0, 8.0);
  c.to = PointCloud(moved);
  const Rigid3 horn = RegisterHorn(c.from, c.to);
  RefineOptions options;
  options.loss = {LossType::kCauchy, 1.0, 1.0};
  const RegistrationRefinement refined =
      RefineRegistration(c.from, c.to, horn, options);
  EXPECT_THAT(refined.rejected_points, testing::ElementsAre(3));
  EXPECT_LT(RelativeDifference(refined.transform, c.truth),
            0.2 * RelativeDifference(horn, c.truth));
  EXPECT_GT(refined.residuals_mm[3], 10.0);
}

TEST(RegistrationRefine, CovarianceWeightingBeatsHornUnderAnisotropicNoise) {
  // EM-like noise: 0.1 mm across, 2 mm along z, seeds 100..199.
  const Eigen::Vector3d sigma(0.1, 0.1, 2.0);
  double horn_squares = 0.0;
  double weighted_squares = 0.0;
  for (uint64_t seed = 100; seed < 200; ++seed) {
    Rng rng(seed);
    const PointCloud from = RandomPoints(8, 100.0, &rng);
    const Rigid3 truth = RandomRigid(500.0, &rng);
    Eigen::Matrix3Xd to = from.Transformed(truth).points();
    std::normal_distribution<double> normal;
    for (int i = 0; i < to.cols(); ++i) {
      for (int a = 0; a < 3; ++a) to(a, i) += sigma[a] * normal(rng);
    }
    const Rigid3 horn = RegisterHorn(from, PointCloud(to));
    PointNoise noise;
    noise.covariances.assign(from.size(),
                             sigma.cwiseAbs2().asDiagonal().toDenseMatrix());
    const Rigid3 weighted =
        RefineRegistration(from, PointCloud(to), horn, {}, noise).transform;
    horn_squares += std::pow(RotationErrorRad(horn, truth), 2);
    weighted_squares += std::pow(RotationErrorRad(weighted, truth), 2);
  }
  // The z noise is the same on every point, so it shifts both translations
  // alike; the rotation is where the weighting pays.
  std::printf("rotation RMS: Horn %.4f, weighted %.4f rad\n",
              std::sqrt(horn_squares / 100), std::sqrt(weighted_squares / 100));
  EXPECT_LT(weighted_squares, 0.25 * horn_squares);
}

TEST(RegistrationRefine, RefusesBadNoiseModels) {
  const Correspondences c = MakeCorrespondences(21, 0.0);
  PointNoise short_weights;
  short_weights.weights.assign(3, 1.0);
  EXPECT_THAT(
      [&] { RefineRegistration(c.from, c.to, c.truth, {}, short_weights); },
      testing::ThrowsMessage<InputError>(
          HasSubstr("weights for 3 points, but there are 8")));
  PointNoise negative;
  negative.weights.assign(8, 1.0);
  negative.weights[5] = -1.0;
  EXPECT_THAT(
      [&] { RefineRegistration(c.from, c.to, c.truth, {}, negative); },
      testing::ThrowsMessage<InputError>(HasSubstr("weight of point 5 is -1")));
  PointNoise singular;
  singular.covariances.assign(8, Eigen::Matrix3d::Identity());
  singular.covariances[2](2, 2) = 0.0;
  EXPECT_THAT([&] { RefineRegistration(c.from, c.to, c.truth, {}, singular); },
              testing::ThrowsMessage<InputError>(HasSubstr(
                  "covariance of point 2 is not symmetric positive definite")));
  PointNoise both = negative;
  both.covariances = singular.covariances;
  EXPECT_THAT([&] { RefineRegistration(c.from, c.to, c.truth, {}, both); },
              testing::ThrowsMessage<InputError>(HasSubstr("not both")));
  RefineOptions bad_loss;
  bad_loss.loss = {LossType::kCauchy, 0.0, 1.0};
  EXPECT_THAT([&] { RefineRegistration(c.from, c.to, c.truth, bad_loss); },
              testing::ThrowsMessage<InputError>(
                  HasSubstr("cauchy loss scale must be a positive")));
}

TEST(RegistrationRefine, RefusesDegeneratePointSets) {
  Eigen::Matrix3Xd line(3, 4);
  line << 0, 1, 2, 3, 0, 2, 4, 6, 0, 3, 6, 9;
  EXPECT_THROW(RefineRegistration(PointCloud(line), PointCloud(line),
                                  Rigid3::Identity()),
               InputError);
}

TEST(RegistrationErrorTerm, AutodiffJacobianMatchesNumeric) {
  Rng rng(31);
  const Eigen::Matrix3d m =
      Eigen::Matrix3d::Random() + 3.0 * Eigen::Matrix3d::Identity();
  std::unique_ptr<ceres::CostFunction> cost(RegistrationErrorTerm::Create(
      Vec3(10.0, -20.0, 30.0), Vec3(1.0, 2.0, 3.0), m));
  const Eigen::Quaterniond q(RandomRotation(&rng));
  double rotation[4] = {q.w(), q.x(), q.y(), q.z()};
  double translation[3] = {5.0, -7.0, 11.0};
  ceres::QuaternionManifold quaternion_manifold;
  EXPECT_TRUE(JacobiansMatchNumeric(*cost, {&quaternion_manifold, nullptr},
                                    {rotation, translation}, 1e-7));
}

}  // namespace
}  // namespace ciscal
