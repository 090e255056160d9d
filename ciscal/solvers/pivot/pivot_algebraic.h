#ifndef CISCAL_SOLVERS_PIVOT_ALGEBRAIC_H_
#define CISCAL_SOLVERS_PIVOT_ALGEBRAIC_H_

#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/pivot/pivot_types.h"

namespace ciscal {

// Throws InputError unless there are enough frames with enough rotation, in
// more than one direction (rotations about a single axis leave the tip
// unobservable); returns the rotation spread (degrees).
double CheckPivotPoses(const std::vector<Rigid3>& poses,
                       const PivotOptions& options);

// Fills the per-frame residuals |F_k tip - post| and their statistics.
void ComputePivotResiduals(const std::vector<Rigid3>& poses,
                           PivotResult* result);

// Algebraic one-step pivot calibration: with F_k = (R_k, p_k) the probe's
// pose in frame k, F_k tip = post, so
//   [R_k  -I] [tip; post] = -p_k   for every k,
// solved in the least-squares sense (the method of the PA1 report, PLUS,
// IGSTK and scikit-surgery, which use an SVD of the stacked system; here its
// 3x3 normal equations, PivotNormalEquations, the same optimum in O(K)).
// Refuses (InputError) too few frames, too little rotation, or rotation about
// one axis only (rank-deficient system), saying what was seen and what is
// needed.
PivotResult SolvePivotAlgebraic(const std::vector<Rigid3>& poses,
                                const PivotOptions& options = {});

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_PIVOT_ALGEBRAIC_H_
