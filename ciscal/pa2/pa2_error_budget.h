#ifndef CISCAL_PA2_PA2_ERROR_BUDGET_H_
#define CISCAL_PA2_PA2_ERROR_BUDGET_H_

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "ciscal/pa2/pa2_pipeline.h"

namespace ciscal {

// The error budget of the navigation points (output2): a seeded Monte Carlo
// through the whole PA2 chain. Each trial adds Gaussian noise, at the levels
// the data show, to the measurements of one source (or of all), reruns the
// chain with the chosen distortion model and pivot method, and records how
// far each navigation tip moved from the nominal one. A source's 95% radius
// at a point is the largest semi-axis of the 95% ellipsoid of those moves'
// second moments, sqrt(7.815 lambda_max), the sphere that holds the
// ellipsoid, as the pivot reports give it (the measurements are already
// noisy, so the spread of the re-estimates is that of the estimate: a
// parametric bootstrap to first order).
enum class ErrorSource {
  kDistortionFit,  // measured C (EM) and D, A (optical) of the calibration
  kPivot,          // the EM pivot frames: tip and marker geometry
  kFiducials,      // the EM fiducial frames and the CT fiducials: F_reg
  kNavigation,     // the navigation frame itself
  kAll,            // all of them at once
};
constexpr int kNumErrorSources = 5;
const char* ErrorSourceName(ErrorSource source);

struct ErrorBudgetOptions {
  int trials = 200;
  uint64_t seed = 1;
  // Noise per coordinate (mm); 0 estimates it from the data (see
  // ErrorBudget). em_sigma_mm, when given, is that of every EM recording.
  // The CT fiducials' default is the rounding of a file that prints two
  // decimals, 0.01 / sqrt(12) mm.
  double em_sigma_mm = 0.0;
  double optical_sigma_mm = 0.0;
  double ct_sigma_mm = 0.01 / 3.4641016151377544;
  // The estimated noise levels come from a finite number of residuals; the
  // trials use their one-sided upper confidence bounds at this level, so
  // that a radius is a 95%-content region at this confidence (a tolerance
  // region) rather than a prediction that trusts the estimates exactly.
  // 0: the estimates themselves.
  double sigma_confidence = 0.95;

  // Throws InputError naming the bad option.
  void Validate() const;
};

struct PointBudget {
  // Indexed by ErrorSource.
  std::array<double, kNumErrorSources> radius_95_mm{};
  // Fitzpatrick's RMS TRE of F_reg at this tip, with the FLE that the FRE
  // implies (<FLE^2> = <FRE^2> / (1 - 2/N)); registration error only.
  double fitzpatrick_tre_rms_mm = 0.0;
};

struct NoiseEstimate {
  double sigma_mm = 0.0;
  double dof = 0.0;  // degrees of freedom of the residuals
};

struct NoiseLevel {
  NoiseEstimate estimate;
  bool given = false;    // ErrorBudgetOptions set it
  double used_mm = 0.0;  // given, or the estimate's upper confidence bound
};

struct ErrorBudget {
  int trials = 0;
  uint64_t seed = 0;
  // The noise levels, per coordinate, each estimated from the recordings it
  // perturbs (they differ: the course's set b has clean pivot frames and
  // noisy fiducial and navigation frames), over their degrees of freedom:
  // the EM pivot frames and the fiducial and navigation frames from the
  // residuals of the probe geometry registered onto them (corrected), the
  // calibration's C from the distortion fit's, optical from those of F_D and
  // F_A over the calibration frames.
  double confidence = 0.0;  // of the upper bounds used (0: the estimates)
  NoiseLevel em_pivot;
  NoiseLevel em_probe;  // fiducial and navigation frames
  NoiseLevel em_calibration;
  NoiseLevel optical;
  double ct_sigma_mm = 0.0;
  std::vector<PointBudget> points;  // one per navigation frame
};

ErrorBudget PredictNavigationError(const Pa2Input& input,
                                   const Pa2Options& options,
                                   const Pa2Result& nominal,
                                   const ErrorBudgetOptions& budget = {});

}  // namespace ciscal

#endif  // CISCAL_PA2_PA2_ERROR_BUDGET_H_
