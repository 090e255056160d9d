#ifndef CISCAL_SOLVERS_PIVOT_PIVOT_DATA_H_
#define CISCAL_SOLVERS_PIVOT_PIVOT_DATA_H_

#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/pivot/probe_poses.h"

namespace ciscal {

// A recording as the methods receive it: the probe's poses with the marker
// geometry they register (from the markers by options.registration, PA1's
// probe frame; a pose recording has no geometry), and the marker frames
// (empty for a pose recording).
struct PivotData {
  std::vector<PointCloud> frames;
  ProbePoses probe;
};

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_PIVOT_PIVOT_DATA_H_
