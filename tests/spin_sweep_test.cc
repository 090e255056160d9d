// The spin calibration's 95% regions on seeded synthetic recordings (issue
// 13 part 3): coverage within 90-98% where the noise is independent and
// where a hand's wobble and a tracker's drift are correlated in time.

#include "bench/spin_sweep.h"

#include <gtest/gtest.h>

namespace ciscal {
namespace {

void ExpectCoverage(const SpinScenario& scenario, uint64_t seed) {
  const SpinSweepResult r = RunSpinSweep(scenario, {}, 1000, seed, 2);
  EXPECT_GE(r.coverage_headline, 0.90);
  EXPECT_LE(r.coverage_headline, 0.98);
  // The axis beats PLUS's closed form on every scenario here.
  EXPECT_LT(r.rms_error_deg, r.plus_rms_error_deg);
}

TEST(SpinSweepTest, IndependentNoise) {
  SpinScenario s;
  s.wobble_correlation_frames = 0.0;
  ExpectCoverage(s, 21);
}

TEST(SpinSweepTest, CorrelatedWobble) { ExpectCoverage(SpinScenario(), 22); }

TEST(SpinSweepTest, WobbleAndTrackerDrift) {
  SpinScenario s;
  s.wobble_deg = 0.2;
  s.orientation_error_deg = 0.2;
  ExpectCoverage(s, 23);
}

TEST(SpinSweepTest, OneShortTwist) {
  SpinScenario s;
  s.spin_range_deg = 60.0;
  s.spin_sweeps = 1.0;
  s.num_frames = 100;
  ExpectCoverage(s, 24);
}

}  // namespace
}  // namespace ciscal
