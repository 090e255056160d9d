#ifndef CISCAL_BENCH_SPIN_SWEEP_H_
#define CISCAL_BENCH_SPIN_SWEEP_H_

#include <cstdint>

#include "ciscal/sim/synthetic_spin.h"
#include "ciscal/solvers/spin/spin_axis.h"

namespace ciscal {

// Seeded trials of the spin calibration on one scenario:
// how often the true axis lies in each claimed 95% region, and the axis
// error of the fixed-shaft model (ciscal/solvers/spin/spin_axis.h) and of
// PLUS's closed form (ciscal/solvers/spin/spin_axis_plus.h). Trial i draws from
// TrialRng(seed, i).
struct SpinSweepResult {
  int trials = 0;
  double coverage_independent = 0.0;  // share inside the 95% region
  double coverage_correlated = 0.0;
  double coverage_headline = 0.0;
  double rms_error_deg = 0.0;  // fixed-shaft model, RMS over trials
  // PLUS's closed form, over the trials it did not refuse, and how many it
  // refused (its axis failing the spin checks).
  double plus_rms_error_deg = 0.0;
  int plus_refused = 0;
  // The same with SlicerIGT's 5 degree input threshold.
  double slicer_rms_error_deg = 0.0;
  int slicer_refused = 0;
  double mean_radius_95_deg = 0.0;  // of the headline region
  double mean_effective_frames = 0.0;
};

SpinSweepResult RunSpinSweep(const SpinScenario& scenario,
                             const SpinAxisOptions& options, int trials,
                             uint64_t seed, int threads = 1);

}  // namespace ciscal

#endif  // CISCAL_BENCH_SPIN_SWEEP_H_
