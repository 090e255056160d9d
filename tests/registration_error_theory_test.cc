#include "ciscal/solvers/registration/registration_error_theory.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ciscal/sim/synthetic.h"
#include "ciscal/solvers/registration/horn_registration.h"

namespace ciscal {
namespace {

TEST(RegistrationErrorTheory, FreFormula) {
  EXPECT_NEAR(PredictedFreRms(4, 1.0), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(PredictedFreRms(100, 2.0), 2.0 * std::sqrt(0.98), 1e-15);
}

TEST(RegistrationErrorTheory, TreAtTheCentroidIsFleOverRootN) {
  Rng rng(31);
  const PointCloud fiducials = RandomPoints(8, 50.0, &rng);
  EXPECT_NEAR(PredictedTreRms(fiducials, fiducials.Centroid(), 1.0),
              1.0 / std::sqrt(8.0), 1e-12);
  // And it grows away from the centroid.
  EXPECT_GT(
      PredictedTreRms(fiducials, fiducials.Centroid() + Vec3(0, 0, 100), 1.0),
      1.0 / std::sqrt(8.0));
}

// A fixed fiducial configuration and target, many noise draws: the
// predictions are first order and hold closely for small noise.
TEST(RegistrationErrorTheory, PredictionsMatchMonteCarlo) {
  constexpr double kSigma = 0.5;
  constexpr int kTrials = 4000;
  RegistrationScenario scenario;
  scenario.num_points = 6;
  scenario.noise_sigma_mm = 0.0;
  Rng rng(32);
  const RegistrationProblem base = GenerateRegistrationProblem(scenario, &rng);
  double fre2 = 0.0, tre2 = 0.0;
  for (int t = 0; t < kTrials; ++t) {
    const PointCloud measured = AddNoise(base.measured, kSigma, &rng);
    const Rigid3 fit = RegisterHorn(base.model, measured);
    fre2 += (base.model.Transformed(fit).points() - measured.points())
                .squaredNorm() /
            base.model.size();
    tre2 += (fit * base.target - base.truth * base.target).squaredNorm();
  }
  const double fle = std::sqrt(3.0) * kSigma;
  EXPECT_NEAR(std::sqrt(fre2 / kTrials), PredictedFreRms(6, fle),
              0.03 * PredictedFreRms(6, fle));
  const double tre = PredictedTreRms(base.model, base.target, fle);
  EXPECT_NEAR(std::sqrt(tre2 / kTrials), tre, 0.05 * tre);
}

}  // namespace
}  // namespace ciscal
