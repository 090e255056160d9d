#ifndef CISCAL_SOLVERS_REFINE_OPTIONS_H_
#define CISCAL_SOLVERS_REFINE_OPTIONS_H_

#include <string>

#include "ciscal/solvers/optim/robust_loss.h"

namespace ciscal {

// Options shared by the Ceres refinements.
struct RefineOptions {
  LossOptions loss;  // scales in mm, see robust_loss.h
  int max_iterations = 100;
  // Standard deviation (mm) of one residual component, used to scale the
  // covariances; 0 estimates it from the residuals of the blocks the loss
  // did not reject, divided by the degrees of freedom.
  double noise_sigma_mm = 0.0;
  bool compute_covariance = true;

  // Throws InputError on bad loss options, an iteration limit below 1, or a
  // negative or non-finite noise sigma.
  void Validate() const;
};

// What the solver did.
struct SolverStats {
  double initial_cost = 0.0;  // Ceres cost 1/2 sum rho(|r|^2), mm^2
  double final_cost = 0.0;
  int iterations = 0;
  bool usable = false;  // ceres::Solver::Summary::IsSolutionUsable()
  std::string report;   // the solver's one-line report
};

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_REFINE_OPTIONS_H_
