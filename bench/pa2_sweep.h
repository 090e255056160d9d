#ifndef CISCAL_BENCH_PA2_SWEEP_H_
#define CISCAL_BENCH_PA2_SWEEP_H_

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "bench/parallel_for.h"
#include "ciscal/sim/synthetic_pa2.h"

namespace ciscal {

// Navigation error against the truth of the PA2 pipeline with each pivot
// method, beside the course's recipe, and the coverage of the error budget,
// over seeded synthetic PA2 sets (GeneratePa2Dataset, noise-free) whose EM
// measurements get a random polynomial distortion of a given RMS strength
// over the calibration volume, then EM noise sigma (DistortPa2EmMeasurements).
// The synthetic sets' layout: the course's PA2 shape (6 fiducials), with 27
// calibration frames (the course has 125; fewer keep the sweep quick) and 8
// navigation frames.
Pa2Scenario Pa2SweepScenario();

struct Pa2SweepConfig {
  std::vector<double> strengths_mm = {0.0, 1.0, 3.0};
  std::vector<double> sigmas_mm = {0.1, 0.3};
  int distortion_degree = 3;  // of the true (monomial) distortion
  int trials = 8;
  uint64_t base_seed = 1;  // trial i of every cell uses TrialRng(seed, i)
  int threads = 1;
  int budget_trials = 40;  // Monte Carlo trials per error source
  Pa2Scenario scenario = Pa2SweepScenario();  // its EM noise is replaced
};

// One method in one cell (or on one course set).
struct Pa2Summary {
  std::string source;  // "synthetic" or the course set's name
  std::string method;  // see Pa2SweepMethods
  double strength_mm = 0.0;
  double sigma_mm = 0.0;
  int trials = 0;
  int failures = 0;  // trials in which the pipeline threw InputError
  // Over the trials that did not fail: the mean of the worst navigation
  // point's error against the truth, the RMS over every point, and the mean
  // and the largest of the worst point's ratio to the baseline's (the
  // course's recipe on synthetic sets, the course's own output2 on its sets).
  double worst_mean_mm = 0.0;
  double rms_mm = 0.0;
  double worst_ratio_mean = 0.0;
  double worst_ratio_max = 0.0;
  // The error budget (the default method only, NAN elsewhere): the share of
  // navigation points inside their predicted 95% radius (all sources), and
  // the median radius and median error over the points.
  double coverage = 0.0;
  double median_radius_mm = 0.0;
  double median_error_mm = 0.0;
};

// The rows' method names: "course_recipe", then ciscal's pipeline with the
// registry's "algebraic", "averaged" and "markers" (the default, which gets
// the budget); on course sets "course_output2" first (the course's file).
std::vector<std::string> Pa2SweepMethods();

// Rows ordered by strength, sigma, then method. Every trial is seeded from
// (base seed, trial index) alone and sums are taken in trial order, so the
// figures do not depend on `threads`.
std::vector<Pa2Summary> RunPa2Sweep(const Pa2SweepConfig& config,
                                    const ProgressCallback& progress = {});

// The same methods on the course's sets at `roots` (file roots with
// -auxilliary2.txt), one row per set and method, the budget with
// `budget_trials` and seed `seed`.
std::vector<Pa2Summary> RunPa2CourseSets(const std::vector<std::string>& roots,
                                         int budget_trials, uint64_t seed,
                                         int threads);

// Columns source,method,strength_mm,sigma_mm,trials,failures,worst_mean_mm,
// rms_mm,worst_ratio_mean,worst_ratio_max,coverage,median_radius_mm,
// median_error_mm.
void WritePa2Csv(const std::vector<Pa2Summary>& rows, std::ostream& out);
void PrintPa2Table(const std::vector<Pa2Summary>& rows, std::ostream& out);

}  // namespace ciscal

#endif  // CISCAL_BENCH_PA2_SWEEP_H_
