#ifndef CISCAL_SOLVERS_SCHUR_COVARIANCE_H_
#define CISCAL_SOLVERS_SCHUR_COVARIANCE_H_

#include <ceres/problem.h>

#include <Eigen/Core>
#include <vector>

namespace ciscal {

// The marginal covariance of the `shared` Euclidean parameter blocks,
//   [(J^T J)^-1]_ss = (V - sum_f W_f^T U_f^-1 W_f)^-1,
// the inverse of the Schur complement of the other ("frame") blocks in the
// Gauss-Newton matrix J^T J = [U W; W^T V] at the current parameter values,
// robust weights and manifolds applied as ceres::Covariance applies them,
// constant blocks held fixed, unit residual covariance (multiply by sigma^2).
// Every residual block may touch, besides shared and constant blocks, at most
// one frame block, and no frame block may be touched by two residual blocks
// (CHECK), so U is block diagonal and the cost is linear in the number of
// frames: per frame a tangent_size x tangent_size inverse, instead of the
// dense SVD of the whole J^T J that ceres::Covariance's DENSE_SVD does
// (1000 frames of the joint pivot model: 2.2 GB).
//
// Returns false, leaving `covariance` untouched, when a frame's U_f or the
// Schur complement is singular (reciprocal condition number below 1e-14, the
// test of ceres::Covariance), i.e. when a direction is unobservable.
bool SchurMarginalCovariance(ceres::Problem* problem,
                             const std::vector<const double*>& shared,
                             Eigen::MatrixXd* covariance);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_SCHUR_COVARIANCE_H_
