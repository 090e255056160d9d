#ifndef CISCAL_SOLVERS_TOOL_FRAME_H_
#define CISCAL_SOLVERS_TOOL_FRAME_H_

#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/pivot_types.h"

namespace ciscal {

// The joint marker model (solvers/pivot_joint.h) estimates the tool's
// marker geometry in a frame of its own (its gauge: the first frame's
// orientation, the markers' centroid as origin). A tracker that reports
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

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_TOOL_FRAME_H_
