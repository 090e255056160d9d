#ifndef CISCAL_SOLVERS_MULTI_PIVOT_MARKERS_H_
#define CISCAL_SOLVERS_MULTI_PIVOT_MARKERS_H_

#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/digitization/multi_pivot.h"

namespace ciscal {

// The marker model of landmark digitizing: one tip and all posts from the
// raw markers, the joint model of pivot_joint.h with a post per frame's
// episode,
//   G_kj = R_k (g_j - tip) + q_e(k) + noise
// over the frames k with a post e(k); the unknowns are the tool's marker
// geometry g_j, every used frame's rotation, one tip and the posts, in
// pivot_joint.h's gauge (RefineJointPosts). The loss acts per frame on its
// summed squared marker residuals at scale c sqrt(n) (loss.scale_mm is a
// frame's RMS marker distance); its scale from the data as for the
// single-post marker model (EstimateNoiseScale on the frames' residual
// norms with 3n - 3 degrees of freedom less the frame's share of the shared
// parameters, AutoLossScale at the rejection_quantile radius), refitting
// until it settles. Start: the pose model (SolveMultiPivot) on `poses`, the
// frames' poses (registered from the markers or the tracker's), with the
// markers' geometry in that tool frame.
//
// Covariance: multi_pivot.h's per-block Newey-West sandwich on the
// estimating equations in theta = (h_1..h_n, q_1..q_P), h_j = g_j - tip,
// every frame's rotation profiled out of its information as
// MarkerModelCorrelatedUncertainty does for one post, mapped to
// [tip; q_1..q_P] (tip = -mean_j h_j); the tracker's field through the
// fitted poses without the loss, as the single-post marker model's total
// (EstimateHonestUncertainty). The tip and its covariance are reported in
// the tool frame of `poses` (ModelToToolFrame of the fitted geometry onto
// the markers in that frame), the posts in the tracker's frame.
// frame_residuals_mm is a frame's RMS marker distance; metric the identity.
//
// Throws InputError on what SolveMultiPivot refuses, on a known tip (the
// pose model digitizes with a given tip) and on frames without the same
// 3 or more markers.
MultiPivotEstimate SolveMultiPivotMarkers(
    const std::vector<PointCloud>& frames, const std::vector<Rigid3>& poses,
    const std::vector<int>& post_of_frame, int num_posts,
    const MultiPivotOptions& options = {});

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_MULTI_PIVOT_MARKERS_H_
