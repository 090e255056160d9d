#ifndef CISCAL_SOLVERS_PROBE_POSES_H_
#define CISCAL_SOLVERS_PROBE_POSES_H_

#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/registration/registration.h"

namespace ciscal {

// A tracked probe's per-frame poses from its markers, as PA1 defines them:
// the probe frame is the first frame's marker centroid with the tracker's
// axes, g_j = G_j(0) - mean(G(0)), and F_k registers g onto G(k).
struct ProbePoses {
  PointCloud geometry;  // g_j, probe coordinates
  std::vector<Rigid3> poses;
};

ProbePoses EstimateProbePoses(const std::vector<PointCloud>& frames,
                              RegistrationMethod method);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_PROBE_POSES_H_
