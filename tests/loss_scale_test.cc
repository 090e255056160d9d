// The loss scale from the data: chi-square quantiles, the robust noise
// estimate, each loss's rejection point.

#include "ciscal/solvers/optim/loss_scale.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ciscal/core/error.h"
#include "ciscal/sim/random.h"
#include "ciscal/sim/synthetic.h"

namespace ciscal {
namespace {

TEST(ChiSquareQuantile, MatchesTables) {
  // R's qchisq.
  EXPECT_NEAR(ChiSquareQuantile(0.95, 3), 7.814727903, 1e-8);
  EXPECT_NEAR(ChiSquareQuantile(0.5, 3), 2.365973884, 1e-8);
  EXPECT_NEAR(ChiSquareQuantile(0.95, 1), 3.841458821, 1e-8);
  EXPECT_NEAR(ChiSquareQuantile(0.05, 15), 7.260944, 1e-5);
  EXPECT_NEAR(ChiSquareQuantile(0.95, 15), 24.99579, 1e-4);
  EXPECT_NEAR(ChiSquareQuantile(0.999, 2), -2 * std::log(0.001), 1e-8);
}

// Norms of 3-D Gaussian errors of sigma per component, then `outliers`
// uniform in [5, 20] mm.
std::vector<double> Residuals(int inliers, int outliers, double sigma,
                              uint64_t seed) {
  Rng rng(seed);
  std::normal_distribution<double> gauss(0.0, sigma);
  std::uniform_real_distribution<double> slip(5.0, 20.0);
  std::vector<double> norms;
  for (int i = 0; i < inliers; ++i) {
    norms.push_back(DrawZyx([&] { return gauss(rng); }).norm());
  }
  for (int i = 0; i < outliers; ++i) norms.push_back(slip(rng));
  return norms;
}

TEST(EstimateNoiseScale, ConsistentForGaussianInliers) {
  const NoiseScale scale = EstimateNoiseScale(Residuals(5000, 0, 0.5, 1), 3);
  EXPECT_TRUE(scale.converged);
  EXPECT_NEAR(scale.sigma_mm, 0.5, 0.02);
  EXPECT_NEAR(scale.radius_mm, std::sqrt(7.814727903) * scale.sigma_mm, 1e-9);
  EXPECT_NEAR(scale.inliers / 5000.0, 0.95, 0.01);
}

TEST(EstimateNoiseScale, NotMovedByOutliersWhereThePlainMedianIs) {
  // 30% outliers: the plain median estimate, the inliers' 71% quantile, is
  // about 20% high; the truncated one within 4%.
  const std::vector<double> norms = Residuals(3500, 1500, 0.5, 2);
  const NoiseScale scale = EstimateNoiseScale(norms, 3);
  EXPECT_NEAR(scale.sigma_mm, 0.5, 0.02);
  std::vector<double> sorted = norms;
  std::nth_element(sorted.begin(), sorted.begin() + 2500, sorted.end());
  const double plain = sorted[2500] / std::sqrt(ChiSquareQuantile(0.5, 3));
  EXPECT_GT(plain, 0.58);
  EXPECT_NEAR(scale.inliers, 0.95 * 3500, 50);
}

TEST(EstimateNoiseScale, OtherDegreesOfFreedom) {
  // A frame of 6 markers after its rotation is fitted: dof 15.
  Rng rng(3);
  std::chi_squared_distribution<double> chi2(15);
  std::vector<double> norms;
  for (int i = 0; i < 4000; ++i) norms.push_back(0.2 * std::sqrt(chi2(rng)));
  EXPECT_NEAR(EstimateNoiseScale(norms, 15).sigma_mm, 0.2, 0.005);
}

TEST(EstimateNoiseScale, ExactDataGetsTheFloorAndTooFewResidualsAreRefused) {
  EXPECT_EQ(EstimateNoiseScale({0.0, 0.0, 0.0}, 3).sigma_mm, kMinNoiseSigmaMm);
  EXPECT_THROW(EstimateNoiseScale({1.0}, 3), InputError);
}

TEST(RejectionPoint, WhereEachLossWeightFallsToOneHalf) {
  EXPECT_NEAR(RejectionPoint(LossType::kHuber), 2.0, 1e-9);
  EXPECT_NEAR(RejectionPoint(LossType::kSoftLOne), std::sqrt(3.0), 1e-9);
  EXPECT_NEAR(RejectionPoint(LossType::kCauchy), 1.0, 1e-9);
  EXPECT_NEAR(RejectionPoint(LossType::kArctan), 1.0, 1e-9);
  EXPECT_NEAR(RejectionPoint(LossType::kTukey), std::sqrt(1.0 - std::sqrt(0.5)),
              1e-9);
  EXPECT_EQ(RejectionPoint(LossType::kTrivial), 0.0);
  EXPECT_EQ(RejectionPoint(LossType::kTolerant), 0.0);
}

TEST(AutoLossScale, RejectsExactlyOutsideTheRadius) {
  for (const LossType type :
       {LossType::kHuber, LossType::kSoftLOne, LossType::kCauchy,
        LossType::kArctan, LossType::kTukey}) {
    SCOPED_TRACE(LossTypeToString(type));
    const double scale = AutoLossScale(type, 3.0);
    const auto loss = MakeLoss(LossOptions{type, scale, 1.0});
    EXPECT_GE(RobustWeight(loss.get(), 2.99 * 2.99), kRejectedWeight);
    EXPECT_LT(RobustWeight(loss.get(), 3.01 * 3.01), kRejectedWeight);
  }
  EXPECT_THROW(AutoLossScale(LossType::kTolerant, 3.0), InputError);
  EXPECT_THROW(AutoLossScale(LossType::kTrivial, 3.0), InputError);
}

}  // namespace
}  // namespace ciscal
