#ifndef CISCAL_BENCH_DISTORTION_SWEEP_H_
#define CISCAL_BENCH_DISTORTION_SWEEP_H_

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "bench/parallel_for.h"
#include "ciscal/sim/synthetic.h"
#include "ciscal/solvers/distortion/distortion_fit.h"
#include "ciscal/solvers/registration/registration.h"

namespace ciscal {

// EM post errors with and without the fitted distortion correction, over
// seeded PA1 data sets (GeneratePa1Dataset, noise-free) whose EM
// measurements get a random polynomial distortion of a given RMS strength
// over the calibration volume, then EM noise sigma.
struct DistortionSweepConfig {
  std::vector<double> strengths_mm = {0.0, 1.0, 2.0, 4.0};
  std::vector<double> sigmas_mm = {0.1, 0.25, 0.5};
  int distortion_degree = 3;  // of the true (monomial) distortion
  int trials = 100;
  uint64_t base_seed = 1;  // trial i of every cell uses TrialRng(seed, i)
  int threads = 1;
  Pa1Scenario scenario;   // its em_noise_mm is replaced by each sigma
  DistortionOptions fit;  // how the correction is chosen
  RegistrationMethod registration = RegistrationMethod::kHorn;
};

// One pivot method, with or without the correction, in one cell.
struct DistortionSummary {
  std::string method;  // e.g. "algebraic_uncorrected", "joint_corrected"
  double strength_mm = 0.0;
  double sigma_mm = 0.0;
  int trials = 0;
  int failures = 0;           // trials in which the pivot threw InputError
  double post_rmse_mm = 0.0;  // over the trials that did not fail
  // The fitted correction in this cell (the same for every method): mean
  // chosen degree and the share of trials that chose the identity.
  double mean_degree = 0.0;
  double identity_fraction = 0.0;
  // The EM pivot markers outside the calibration volume, where the
  // correction extrapolates: their share, and the largest distance (mm).
  double outside_fraction = 0.0;
  double max_outside_mm = 0.0;
  // The systematic error left at the true pivot marker positions x, noise
  // aside: RMS of |D(x) - x| uncorrected, of |C(D(x)) - x| corrected; over
  // all markers, and over those whose D(x) lies inside or outside the
  // calibration volume (NAN when there are none).
  double marker_bias_rms_mm = 0.0;
  double inside_bias_rms_mm = 0.0;
  double outside_bias_rms_mm = 0.0;
};

// Rows ordered by strength, sigma, then method: algebraic and joint model
// (EstimatePivot with the registry's "algebraic" and "markers"), each
// uncorrected then corrected. Every trial is seeded from (base seed, trial
// index) alone and sums are taken in trial order, so the figures do not depend
// on `threads`.
std::vector<DistortionSummary> RunDistortionSweep(
    const DistortionSweepConfig& config, const ProgressCallback& progress = {});

// Columns method,strength_mm,sigma_mm,trials,failures,post_rmse_mm,
// marker_bias_rms_mm,inside_bias_rms_mm,outside_bias_rms_mm,mean_degree,
// identity_fraction,outside_fraction,max_outside_mm.
void WriteDistortionCsv(const std::vector<DistortionSummary>& rows,
                        std::ostream& out);
// A table for people.
void PrintDistortionTable(const std::vector<DistortionSummary>& rows,
                          std::ostream& out);

}  // namespace ciscal

#endif  // CISCAL_BENCH_DISTORTION_SWEEP_H_
