#ifndef CISCAL_SOLVERS_PIVOT_POSE_REFINE_H_
#define CISCAL_SOLVERS_PIVOT_POSE_REFINE_H_

#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/optim/refine_options.h"
#include "ciscal/solvers/pivot/pivot_types.h"

namespace ciscal {

// Pose-level robust pivot calibration: with F_k the probe's pose in frame k,
//   min_{tip, post} sum_k rho(|F_k tip - post|^2),
// one residual block per frame, so a robust loss down-weights whole frames in
// which the tip slipped. With the trivial loss this is the algebraic
// least-squares problem (same optimum). Starts from `initial` (normally
// SolvePivotAlgebraic's result). The covariances of tip and post come from
// ceres::Covariance at the solution (robust weights included), scaled by
// sigma^2 (given, or |r|^2 / (3K' - 6) over the K' frames not rejected).
// With a tool-frame `metric` S (ciscal/solvers/uncertainty/pivot_pose_metric.h)
// the residual is S R_k^T (F_k tip - post): the loss, the rejection and sigma
// see its norm (frame_residuals_mm stay |F_k tip - post|), and
// estimate.pose_metric = S. Throws InputError on bad loss options, or when the
// loss rejected all but two frames or more (CheckKept).
PivotEstimate RefinePivotPoses(
    const std::vector<Rigid3>& poses, const PivotResult& initial,
    const RefineOptions& options = {},
    const Eigen::Matrix3d& metric = Eigen::Matrix3d::Identity());

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_PIVOT_POSE_REFINE_H_
