#ifndef CISCAL_SOLVERS_TOOL_FRAME_H_
#define CISCAL_SOLVERS_TOOL_FRAME_H_

#include <Eigen/Core>
#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/pivot/pivot_types.h"

namespace ciscal {

// The joint marker model (ciscal/solvers/estimators/pivot_joint.h) estimates
// the tool's marker geometry in a frame of its own (its gauge: the first
// frame's orientation, the markers' centroid as origin). A tracker that reports
// poses as well as markers (NDI ToolTracker) defines the tool frame by its
// tool definition file; navigation software needs the tip there.
//
// The markers in the tracker's tool frame, m_j = mean_k F_k^-1 G_kj, from
// the tracker's poses F_k and measured markers G_kj (3xM each, M the same
// in every frame). Throws InputError when the counts disagree.
PointCloud MarkersInToolFrame(const std::vector<Rigid3>& poses,
                              const std::vector<PointCloud>& markers);

// The transform from the marker model's frame to the tracker's tool frame:
// Horn's registration of the model's `geometry` onto `tool_markers` (the
// same markers in the same order), so a tip t of the model is
// ModelToToolFrame(...) * t in the tool frame.
Rigid3 ModelToToolFrame(const PointCloud& geometry,
                        const PointCloud& tool_markers);

// A marker-model estimate's tip (and the tip's independent-noise
// covariance, when valid) moved from the model's frame into the tool frame
// of `poses`, the poses of `markers`' frames (ModelToToolFrame of its
// geometry onto MarkersInToolFrame(poses, markers)).
void MoveTipToToolFrame(const std::vector<Rigid3>& poses,
                        const std::vector<PointCloud>& markers,
                        PivotEstimate* estimate);

// d tip_tool / d(h_1..h_n) (3 x 3n) of the marker model's tip in a tool
// frame defined by the markers themselves: tip_tool = mbar - R hbar, R and
// the centroids those of the registration of h_j = g_j - tip (the model's
// parameters) onto the tool frame's markers, whose rotation from the model's
// frame is `r`. A rotation of the model's gauge (its first frame's axes),
// dh_j = phi x h_j, moves tip_tool by 0: the tip's covariance through this
// Jacobian is that of the tip relative to the markers, which is what a user
// of the calibration applies, not of the tip in axes fixed by one frame's
// noisy rotation. With r = I and the model's own geometry as the tool
// frame's markers, it is the model's tip, gauge-free.
Eigen::MatrixXd TipInToolFrameJacobian(const PointCloud& geometry,
                                       const Vec3& tip,
                                       const Eigen::Matrix3d& r);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_TOOL_FRAME_H_
