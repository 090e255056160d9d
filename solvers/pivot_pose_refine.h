#ifndef CISCAL_SOLVERS_PIVOT_POSE_REFINE_H_
#define CISCAL_SOLVERS_PIVOT_POSE_REFINE_H_

#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/pivot_types.h"
#include "ciscal/solvers/refine_options.h"

namespace ciscal {

// Pose-level robust pivot calibration: with F_k the probe's pose in frame k,
//   min_{tip, post} sum_k rho(|F_k tip - post|^2),
// one residual block per frame, so a robust loss down-weights whole frames in
// which the tip slipped. With the trivial loss this is the algebraic
// least-squares problem (same optimum). Starts from `initial` (normally
// SolvePivotAlgebraic's result). The covariances of tip and post come from
// ceres::Covariance at the solution (robust weights included), scaled by
// sigma^2 (given, or |r|^2 / (3K' - 6) over the K' frames not rejected).
// Throws InputError on bad loss options, or when the loss rejected all but
// two frames or more (CheckKept).
PivotEstimate RefinePivotPoses(const std::vector<Rigid3>& poses,
                               const PivotResult& initial,
                               const RefineOptions& options = {});

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_PIVOT_POSE_REFINE_H_
