#include "ciscal/solvers/optim/robust_loss.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "ciscal/core/error.h"
#include "ciscal/solvers/optim/loss_slope.h"
#include "ciscal/solvers/registration/point_uncertainty.h"

namespace ciscal {
namespace {

using testing::AllOf;
using testing::HasSubstr;

double Rho(const ceres::LossFunction& loss, double s) {
  double rho[3];
  loss.Evaluate(s, rho);
  return rho[0];
}

TEST(RobustLoss, BuildsEveryCeresLossAndNamesItBothWays) {
  std::vector<std::string> names;
  for (LossType type : AllLossTypes()) {
    names.push_back(LossTypeToString(type));
    SCOPED_TRACE(names.back());
    LossType parsed = LossType::kTrivial;
    EXPECT_TRUE(StringToLossType(names.back(), &parsed));
    EXPECT_EQ(parsed, type);
    EXPECT_EQ(ParseLossType(names.back()), type);
    EXPECT_NE(MakeLoss({type, 2.0, 0.5}), nullptr);
  }
  EXPECT_THAT(names,
              testing::ElementsAre("trivial", "huber", "softl1", "cauchy",
                                   "arctan", "tolerant", "tukey"));
  LossType untouched = LossType::kCauchy;
  EXPECT_FALSE(StringToLossType("Huber", &untouched));
  EXPECT_EQ(untouched, LossType::kCauchy);
}

TEST(RobustLoss, ScaleIsAResidualDistanceInMm) {
  // Far below the scale every loss but the tolerant one is least squares.
  const double c = 2.0;
  const double small = 1e-4 * c * c;
  for (LossType type : AllLossTypes()) {
    if (type == LossType::kTolerant) continue;
    SCOPED_TRACE(LossTypeToString(type));
    const auto loss = MakeLoss({type, c, 1.0});
    EXPECT_NEAR(Rho(*loss, small), small, 1e-3 * small);
    EXPECT_NEAR(RobustWeight(loss.get(), small), 1.0, 1e-3);
  }
  // Huber is quadratic up to |r| = c, then linear: 2 c |r| - c^2.
  const auto huber = MakeLoss({LossType::kHuber, c, 1.0});
  EXPECT_DOUBLE_EQ(Rho(*huber, c * c), c * c);
  EXPECT_DOUBLE_EQ(Rho(*huber, 9.0 * c * c), 2.0 * c * 3.0 * c - c * c);
  // The arctan loss is built with c^2, so it saturates at pi/2 c^2.
  const auto arctan = MakeLoss({LossType::kArctan, c, 1.0});
  EXPECT_NEAR(Rho(*arctan, 1e12), M_PI / 2.0 * c * c, 1e-6);
  // Tukey's cost stops growing at |r| = c.
  const auto tukey = MakeLoss({LossType::kTukey, c, 1.0});
  EXPECT_DOUBLE_EQ(Rho(*tukey, 4.0 * c * c), c * c / 3.0);
}

TEST(RobustLoss, RejectionThresholdsAreTheDocumentedOnes) {
  const double c = 1.5;
  const auto weight = [c](const std::string& name, double r) {
    return RobustWeight(MakeLoss({ParseLossType(name), c, 1.0}).get(), r * r);
  };
  EXPECT_NEAR(weight("huber", 2.0 * c), kRejectedWeight, 1e-12);
  EXPECT_NEAR(weight("cauchy", c), kRejectedWeight, 1e-12);
  EXPECT_NEAR(weight("arctan", c), kRejectedWeight, 1e-12);
  EXPECT_NEAR(weight("softl1", std::sqrt(3.0) * c), kRejectedWeight, 1e-12);
  EXPECT_NEAR(weight("tukey", std::sqrt(1.0 - std::sqrt(0.5)) * c),
              kRejectedWeight, 1e-12);
  // Least squares and the tolerant loss never down-weight.
  EXPECT_EQ(weight("trivial", 100.0), 1.0);
  EXPECT_GE(weight("tolerant", 100.0), 1.0);
  EXPECT_EQ(RobustWeight(nullptr, 1e6), 1.0);
}

TEST(RobustLoss, ScaledOptionsScaleBothScales) {
  const LossOptions scaled =
      ScaledLossOptions({LossType::kTolerant, 2.0, 0.5}, 3.0);
  EXPECT_EQ(scaled.type, LossType::kTolerant);
  EXPECT_DOUBLE_EQ(scaled.scale_mm, 6.0);
  EXPECT_DOUBLE_EQ(scaled.scale2_mm, 1.5);
}

TEST(RobustLoss, UnknownNameListsTheValidOnes) {
  EXPECT_THAT([] { ParseLossType("hubber"); },
              testing::ThrowsMessage<InputError>(
                  AllOf(HasSubstr("unknown loss 'hubber'"),
                        HasSubstr("trivial, huber, softl1, cauchy, arctan, "
                                  "tolerant, tukey"))));
}

TEST(RobustLoss, RefusesNonPositiveScales) {
  EXPECT_THAT(
      [] {
        MakeLoss({LossType::kCauchy, 0.0, 1.0});
      },
      testing::ThrowsMessage<InputError>(
          HasSubstr("cauchy loss scale must be a positive")));
  EXPECT_THAT(
      [] {
        MakeLoss({LossType::kHuber, -1.0, 1.0});
      },
      testing::ThrowsMessage<InputError>(HasSubstr("positive")));
  EXPECT_THAT(
      [] {
        MakeLoss({LossType::kHuber, NAN, 1.0});
      },
      testing::ThrowsMessage<InputError>(HasSubstr("positive")));
  EXPECT_THAT(
      [] {
        MakeLoss({LossType::kTolerant, 1.0, 0.0});
      },
      testing::ThrowsMessage<InputError>(
          HasSubstr("second scale must be a positive")));
  // Least squares has no scale to check.
  EXPECT_NE(MakeLoss({LossType::kTrivial, 0.0, 0.0}), nullptr);
}

// speed: the reweighting's derivatives without the loss's value.
TEST(LossSlope, GivesTheCeresLossDerivativesAndWeight) {
  for (LossType type : AllLossTypes()) {
    SCOPED_TRACE(LossTypeToString(type));
    const LossOptions options{type, 1.7, 0.6};
    const std::unique_ptr<ceres::LossFunction> loss = MakeLoss(options);
    const LossSlope slope(options);
    for (double s : {0.0, 1e-3, 0.4, 1.0, 2.89, 7.5, 40.0, 1e4, 1e12}) {
      double rho[3], d1, d2;
      loss->Evaluate(s, rho);
      slope.Evaluate(s, &d1, &d2);
      EXPECT_DOUBLE_EQ(d1, rho[1]) << s;
      EXPECT_DOUBLE_EQ(d2, rho[2]) << s;
      EXPECT_DOUBLE_EQ(slope.Weight(s), RobustWeight(loss.get(), s)) << s;
    }
  }
}

TEST(PointUncertainty, AxesAndSigmasOfADiagonalCovariance) {
  const PointUncertainty u =
      MakePointUncertainty(Eigen::Vector3d(9.0, 1.0, 4.0).asDiagonal());
  ASSERT_TRUE(u.valid);
  EXPECT_TRUE(u.sigma_mm.isApprox(Vec3(3.0, 1.0, 2.0)));
  const double k = std::sqrt(kChiSquare3Dof95);
  EXPECT_TRUE(u.semi_axes_95_mm.isApprox(k * Vec3(1.0, 2.0, 3.0)));
  EXPECT_NEAR(std::abs(u.axes.col(2).dot(Vec3::UnitX())), 1.0, 1e-12);
  // On the ellipsoid's longest semi-axis the distance is the quantile.
  EXPECT_NEAR(MahalanobisSquared(u, u.semi_axes_95_mm[2] * Vec3::UnitX()),
              kChiSquare3Dof95, 1e-9);
}

}  // namespace
}  // namespace ciscal
