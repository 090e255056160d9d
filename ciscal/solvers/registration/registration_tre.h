#ifndef CISCAL_SOLVERS_REGISTRATION_TRE_H_
#define CISCAL_SOLVERS_REGISTRATION_TRE_H_

#include <Eigen/Core>
#include <vector>

#include "ciscal/core/point_cloud.h"

namespace ciscal {

// First-order target registration error of a (weighted) paired-point
// registration with anisotropic, inhomogeneous localisation error:
// A. Danilchenko, J. M. Fitzpatrick, "General approach to first-order error
// prediction in rigid point registration", IEEE TMI 30(3), 2011.
//
// The fit minimises sum_i e_i^T W_i e_i, e_i = T(m_i) - f_i, and pair i's
// localisation error eps_i (both points' errors, in fixed coordinates) has
// covariance Sigma_i. Perturbing T on the left by a small rotation d_theta
// about c (the fiducials' centroid in fixed coordinates) and a translation
// d_t, p = (d_theta, d_t), and with y_i = T(m_i):
//   J_i = [ -[y_i - c]_x  I ],   H = sum_i J_i^T W_i J_i,
//   p = H^-1 sum_i J_i^T W_i eps_i,
//   Cov(p) = H^-1 (sum_i J_i^T W_i Sigma_i W_i J_i) H^-1,
//   TRE(r) = J_r p,  Cov(TRE(r)) = J_r Cov(p) J_r^T,  J_r = [ -[r - c]_x  I ],
// r the target in fixed coordinates. With W_i = Sigma_i^-1 (the weighted
// refinement) Cov(p) = H^-1; with W_i = I (Horn, SVD) it is the sandwich.
// For Sigma_i = sigma^2 I and W_i = I, trace Cov(TRE) is Fitzpatrick, West
// and Maurer's <TRE^2> = <FLE^2>/N (1 + 1/3 sum_k d_k^2/f_k^2) with <FLE^2>
// = 3 sigma^2 (PredictedTreRms, registration_error_theory.h).
//
// `fixed_fiducials` are T(m_i) (or the f_i; to first order the same);
// `covariances` Sigma_i; `weights` W_i, or empty for W_i = I. Returns one
// 3x3 covariance (mm^2, fixed coordinates) per target. CHECKs the sizes and
// at least 3 non-collinear fiducials (H invertible).
std::vector<Eigen::Matrix3d> PredictTreCovariances(
    const PointCloud& fixed_fiducials,
    const std::vector<Eigen::Matrix3d>& covariances,
    const std::vector<Eigen::Matrix3d>& weights,
    const PointCloud& fixed_targets);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_REGISTRATION_TRE_H_
