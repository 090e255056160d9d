#ifndef CISCAL_BENCH_REGISTRATION_SWEEP_H_
#define CISCAL_BENCH_REGISTRATION_SWEEP_H_

#include <cstdint>
#include <iosfwd>
#include <vector>

#include "ciscal/sim/synthetic.h"
#include "ciscal/solvers/registration/registration.h"

namespace ciscal {

// Measured registration errors beside Fitzpatrick's predictions, over
// seeded problems (GenerateRegistrationProblem: random model points, random
// pose, isotropic noise, a target 150 mm from the centroid).
struct RegistrationSweepConfig {
  std::vector<int> num_points = {4, 6, 8, 16, 32};
  std::vector<double> sigmas_mm = {0.1, 0.5, 1.0};
  std::vector<RegistrationMethod> methods = {RegistrationMethod::kHorn,
                                             RegistrationMethod::kSvd};
  int trials = 1000;
  uint64_t base_seed = 1;  // trial i of every cell uses TrialRng(seed, i)
  RegistrationScenario scenario;  // num_points and sigma set per cell
};

struct RegistrationSummary {
  RegistrationMethod method = RegistrationMethod::kHorn;
  int num_points = 0;
  double sigma_mm = 0.0;
  int trials = 0;
  // RMS over trials of the per-trial RMS fiducial residual, and of the
  // target error; the predictions' RMS over the same configurations.
  double fre_rms_mm = 0.0;
  double fre_predicted_mm = 0.0;
  double tre_rms_mm = 0.0;
  double tre_predicted_mm = 0.0;
};

std::vector<RegistrationSummary> RunRegistrationSweep(
    const RegistrationSweepConfig& config);

// Columns method,num_points,sigma_mm,trials,fre_rms_mm,fre_predicted_mm,
// tre_rms_mm,tre_predicted_mm.
void WriteRegistrationCsv(const std::vector<RegistrationSummary>& rows,
                          std::ostream& out);

}  // namespace ciscal

#endif  // CISCAL_BENCH_REGISTRATION_SWEEP_H_
