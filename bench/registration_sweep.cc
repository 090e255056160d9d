#include "bench/registration_sweep.h"

#include <cmath>
#include <cstdio>
#include <ostream>

#include "ciscal/sim/random.h"
#include "ciscal/solvers/registration/registration_error_theory.h"

namespace ciscal {

std::vector<RegistrationSummary> RunRegistrationSweep(
    const RegistrationSweepConfig& config) {
  std::vector<RegistrationSummary> rows;
  for (int n : config.num_points) {
    for (double sigma : config.sigmas_mm) {
      RegistrationScenario scenario = config.scenario;
      scenario.num_points = n;
      scenario.noise_sigma_mm = sigma;
      const double fle = std::sqrt(3.0) * sigma;
      for (RegistrationMethod method : config.methods) {
        double fre2 = 0.0, tre2 = 0.0, tre_pred2 = 0.0;
        for (int t = 0; t < config.trials; ++t) {
          Rng rng = TrialRng(config.base_seed, t);
          const RegistrationProblem problem =
              GenerateRegistrationProblem(scenario, &rng);
          const Rigid3 fit = Register(method, problem.model, problem.measured);
          fre2 +=
              std::pow(ComparePoints(problem.model.Transformed(fit).points(),
                                     problem.measured.points())
                           .rms,
                       2);
          tre2 += (fit * problem.target - problem.truth * problem.target)
                      .squaredNorm();
          tre_pred2 +=
              std::pow(PredictedTreRms(problem.model, problem.target, fle), 2);
        }
        RegistrationSummary row;
        row.method = method;
        row.num_points = n;
        row.sigma_mm = sigma;
        row.trials = config.trials;
        row.fre_rms_mm = std::sqrt(fre2 / config.trials);
        row.fre_predicted_mm = PredictedFreRms(n, fle);
        row.tre_rms_mm = std::sqrt(tre2 / config.trials);
        row.tre_predicted_mm = std::sqrt(tre_pred2 / config.trials);
        rows.push_back(row);
      }
    }
  }
  return rows;
}

void WriteRegistrationCsv(const std::vector<RegistrationSummary>& rows,
                          std::ostream& out) {
  out << "method,num_points,sigma_mm,trials,fre_rms_mm,fre_predicted_mm,"
         "tre_rms_mm,tre_predicted_mm\n";
  char line[256];
  for (const RegistrationSummary& r : rows) {
    std::snprintf(line, sizeof(line), "%s,%d,%g,%d,%.6g,%.6g,%.6g,%.6g\n",
                  RegistrationMethodName(r.method), r.num_points, r.sigma_mm,
                  r.trials, r.fre_rms_mm, r.fre_predicted_mm, r.tre_rms_mm,
                  r.tre_predicted_mm);
    out << line;
  }
}

}  // namespace ciscal
