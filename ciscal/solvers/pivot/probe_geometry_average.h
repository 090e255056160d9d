#ifndef CISCAL_SOLVERS_PROBE_GEOMETRY_AVERAGE_H_
#define CISCAL_SOLVERS_PROBE_GEOMETRY_AVERAGE_H_

#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/pivot/probe_poses.h"
#include "ciscal/solvers/registration/registration.h"

namespace ciscal {

struct GeometryAverageOptions {
  int max_iterations = 20;
  // Stop when no marker of the geometry moves more than this (mm).
  double tolerance_mm = 1e-10;
};

struct AveragedProbePoses {
  ProbePoses probe;  // geometry and per-frame poses
  int iterations = 0;
  double last_change_mm = 0.0;  // largest marker move in the last iteration
};

// Probe poses with the marker geometry averaged over all frames instead of
// taken from the first frame alone (generalised Procrustes analysis):
//   g^(0) = G(0) - mean(G(0));  F_k = Register(g^(i), G(k));
//   g^(i+1) = mean_k F_k^-1 G(k), re-centred on its centroid,
// until the geometry stops moving. Each step lowers
// sum_kj |F_k g_j - G_kj|^2, so it converges to the least-squares geometry.
// The probe frame is the averaged markers' centroid, its axes those of the
// first frame's fit. J. C. Gower, "Generalized Procrustes analysis",
// Psychometrika 40(1), 1975.
AveragedProbePoses EstimateProbePosesAveraged(
    const std::vector<PointCloud>& frames, RegistrationMethod method,
    const GeometryAverageOptions& options = {});

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_PROBE_GEOMETRY_AVERAGE_H_
