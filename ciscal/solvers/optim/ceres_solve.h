#ifndef CISCAL_SOLVERS_CERES_SOLVE_H_
#define CISCAL_SOLVERS_CERES_SOLVE_H_

#include <ceres/problem.h>
#include <ceres/types.h>

#include <Eigen/Core>
#include <array>
#include <vector>

#include "ciscal/solvers/optim/refine_options.h"

namespace ciscal {

// Solves a small refinement problem (Levenberg-Marquardt, tight tolerances
// so that a least-squares refinement reaches the closed-form optimum to
// ~1e-12, single thread) and reports what the solver did. Dense QR by
// default; problems with many per-frame blocks that only meet through a few
// shared ones (the joint pivot model) pass DENSE_SCHUR, which eliminates the
// per-frame blocks and solves a small system in the shared ones.
SolverStats SolveProblem(
    const RefineOptions& options, ceres::Problem* problem,
    ceres::LinearSolverType linear_solver = ceres::DENSE_QR);

// The joint covariance (J^T J)^-1 of the listed Euclidean parameter blocks at
// the current parameter values, robust weights included, assuming unit
// residual covariance: multiply by sigma^2 for residuals in mm, which is the
// same as whitening them by 1/sigma first. Uses SPARSE_QR, and DENSE_SVD
// where that fails, so that a rank deficiency is detected rather than
// hidden; returns false if J^T J is singular (an unobservable direction) and
// leaves `covariance` untouched.
bool ParameterCovariance(const std::vector<const double*>& blocks,
                         ceres::Problem* problem, Eigen::MatrixXd* covariance);

// A rotation as Ceres' QuaternionManifold holds it, [w, x, y, z].
using CeresQuaternion = std::array<double, 4>;
CeresQuaternion ToCeresQuaternion(const Eigen::Matrix3d& rotation);
// Normalised first, as the manifold may leave it off unit length by rounding.
Eigen::Matrix3d FromCeresQuaternion(const CeresQuaternion& q);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_CERES_SOLVE_H_
