#ifndef CISCAL_SOLVERS_PIVOT_ALGEBRAIC_UNCERTAINTY_H_
#define CISCAL_SOLVERS_PIVOT_ALGEBRAIC_UNCERTAINTY_H_

#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/pivot/pivot_types.h"

namespace ciscal {

// The first-order covariance of the algebraic pivot solution x = [tip; post]
// of A x = b (A = [R_k  -I] stacked, see SolvePivotAlgebraic):
//   Cov(x) = sigma^2 (A^T A)^-1,
// treating the 3K equations as independent with equal variance sigma^2, and
// sigma^2 = |A x - b|^2 / (3K - 6) unless `noise_sigma_mm` > 0 gives it.
// Returns the algebraic result as a PivotEstimate with zero iterations and
// no rejected frames.
PivotEstimate AlgebraicPivotUncertainty(const std::vector<Rigid3>& poses,
                                        const PivotResult& algebraic,
                                        double noise_sigma_mm = 0.0);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_PIVOT_ALGEBRAIC_UNCERTAINTY_H_
