#ifndef CISCAL_SOLVERS_REGISTRATION_REFINE_H_
#define CISCAL_SOLVERS_REGISTRATION_REFINE_H_

#include <Eigen/Core>
#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/optim/refine_options.h"

namespace ciscal {

// Per-point noise model for the refinement; give at most one of the two.
struct PointNoise {
  // w_i > 0: point i's residual is scaled by sqrt(w_i).
  std::vector<double> weights;
  // Sigma_i (mm^2), symmetric positive definite: point i's residual is
  // whitened by the square-root information L_i^T, with L_i L_i^T =
  // Sigma_i^-1 (Cholesky), so anisotropic (EM) noise is weighted properly.
  std::vector<Eigen::Matrix3d> covariances;
};

struct RegistrationRefinement {
  Rigid3 transform = Rigid3::Identity();  // maps `from` onto `to`
  std::vector<double> residuals_mm;       // |R a_i + t - b_i|, unweighted
  double rms_mm = 0.0;
  // Points whose robust weight fell below kRejectedWeight, ascending.
  std::vector<int> rejected_points;
  SolverStats solver;
};

// Robust, weighted rigid registration:
//   min_{R,t} sum_i rho(|S_i (R a_i + t - b_i)|^2),
// S_i the identity, sqrt(w_i) I or the square-root information of Sigma_i,
// the rotation a unit quaternion on ceres::QuaternionManifold. Starts from
// `initial` (normally RegisterHorn's result); with the trivial loss and no
// weights it converges to Horn's optimum. Throws InputError on mismatched or
// degenerate point sets (CheckRegistrationInput), bad loss options, or a
// noise model of the wrong size, a non-positive weight or a covariance that
// is not positive definite.
RegistrationRefinement RefineRegistration(const PointCloud& from,
                                          const PointCloud& to,
                                          const Rigid3& initial,
                                          const RefineOptions& options = {},
                                          const PointNoise& noise = {});

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_REGISTRATION_REFINE_H_
