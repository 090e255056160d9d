#ifndef CISCAL_SOLVERS_PIVOT_CRLB_H_
#define CISCAL_SOLVERS_PIVOT_CRLB_H_

#include <vector>

#include "ciscal/core/point_cloud.h"

namespace ciscal {

// The Cramér–Rao bound of the post under the joint marker-level pivot model
//   G_kj = R_k (g_j - tip) + post + e_kj,   e_kj ~ N(0, diag(sigma^2)),
// with unknowns every frame's rotation R_k (3 local parameters each), the
// marker geometry g_j, the tip and the post. The Fisher information
// I = sum_kj J_kj^T diag(sigma)^-2 J_kj is evaluated at the truth.
//
// Gauge: the probe frame is arbitrary (moving g and tip together by a rigid
// motion, and the R_k with it, leaves every residual unchanged), so I has a
// 6-dimensional null space. The post does not depend on the gauge, which
// makes it estimable: its bound is the post block of the Moore–Penrose
// pseudo-inverse of I (any generalised inverse gives the same block), and no
// gauge is fixed. An unbiased estimator's post covariance C satisfies
// C >= the returned 3x3 matrix; sqrt(trace) bounds its RMSE.
//
// `poses` are the true probe-to-tracker transforms (only their rotations
// enter), `geometry` and `tip` in probe coordinates, `sigma_mm` per tracker
// axis (all > 0). Frames known to be outliers should be left out by the
// caller: the result is then the bound of an estimator told which frames to
// drop.
Eigen::Matrix3d PivotPostCrlb(const std::vector<Rigid3>& poses,
                              const PointCloud& geometry, const Vec3& tip,
                              const Vec3& sigma_mm);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_PIVOT_CRLB_H_
