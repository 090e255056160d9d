// spin_accuracy: seeded coverage of the spin calibration's 95% regions and
// its axis error against PLUS's closed form (on every frame, and with
// SlicerIGT's 5 degree input threshold), on synthetic spin recordings
//. Prints one row per scenario.

#include <gflags/gflags.h>

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "apps/app_main.h"
#include "bench/spin_sweep.h"
#include "ciscal/core/error.h"

DEFINE_int32(trials, 1000, "Trials per scenario.");
DEFINE_uint64(seed, 1, "Base seed (trial i uses TrialRng(seed, i)).");
DEFINE_int32(threads, 2, "Threads (the figures do not depend on it).");
DEFINE_int32(frames, 200, "Frames per recording.");
DEFINE_double(bandwidth_factor, 3.5,
              "Multiplies Andrews' bandwidth of the correlation-aware "
              "covariance (SpinAxisOptions' default: 3.5).");

namespace ciscal {
namespace {

int Run(const std::vector<std::string>& args) {
  if (!args.empty()) throw InputError("spin_accuracy takes no arguments");
  CheckFlagRange("trials", FLAGS_trials, 1, 1000000);
  CheckFlagRange("frames", FLAGS_frames, 10, 1000000);
  std::vector<std::pair<std::string, SpinScenario>> scenarios;
  SpinScenario base;
  base.num_frames = FLAGS_frames;
  SpinScenario independent = base;
  independent.wobble_correlation_frames = 0.0;
  scenarios.emplace_back("independent wobble 0.5 deg", independent);
  scenarios.emplace_back("wobble 0.5 deg, 15 frames", base);
  SpinScenario drift = base;
  drift.wobble_deg = 0.2;
  drift.orientation_error_deg = 0.2;
  scenarios.emplace_back("wobble 0.2 + drift 0.2 deg", drift);
  SpinScenario short_spin = base;
  short_spin.spin_range_deg = 60.0;
  short_spin.spin_sweeps = 1.0;
  scenarios.emplace_back("one 60 deg twist", short_spin);
  std::printf("spin_accuracy: %d trials per scenario, %d frames, seed %llu\n",
              FLAGS_trials, FLAGS_frames,
              static_cast<unsigned long long>(FLAGS_seed));
  std::printf("%-28s %8s %8s %8s %8s %8s %7s %8s %7s %8s %7s\n", "scenario",
              "cov_iid", "cov_corr", "cov_head", "rms_deg", "r95_deg", "eff_fr",
              "plus_rms", "plus_no", "slicer", "sl_no");
  CheckFlagRange("bandwidth_factor", FLAGS_bandwidth_factor, 0.1, 100.0);
  SpinAxisOptions options;
  options.correlated.bandwidth_factor = FLAGS_bandwidth_factor;
  for (const auto& [name, scenario] : scenarios) {
    const SpinSweepResult r = RunSpinSweep(scenario, options, FLAGS_trials,
                                           FLAGS_seed, FLAGS_threads);
    std::printf(
        "%-28s %8.3f %8.3f %8.3f %8.4f %8.4f %7.1f %8.4f %7d %8.4f %7d\n",
        name.c_str(), r.coverage_independent, r.coverage_correlated,
        r.coverage_headline, r.rms_error_deg, r.mean_radius_95_deg,
        r.mean_effective_frames, r.plus_rms_error_deg, r.plus_refused,
        r.slicer_rms_error_deg, r.slicer_refused);
  }
  return 0;
}

}  // namespace
}  // namespace ciscal

int main(int argc, char** argv) {
  return ciscal::AppMain(
      argc, argv,
      "Coverage of the spin calibration's 95% regions and its axis error "
      "against PLUS's, on seeded synthetic spin recordings.\n"
      "Usage: spin_accuracy [--trials=N] [--seed=N] [--frames=N] "
      "[--threads=N]",
      ciscal::Run);
}
