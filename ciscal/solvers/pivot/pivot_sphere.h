#ifndef CISCAL_SOLVERS_PIVOT_SPHERE_H_
#define CISCAL_SOLVERS_PIVOT_SPHERE_H_

#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/pivot/pivot_types.h"

namespace ciscal {

// Sphere-fitting pivot calibration: while the tool pivots, every marker j
// moves on a sphere about the post, |G_kj - post|^2 = r_j^2. With
// d_j = r_j^2 - |post|^2 that is linear,
//   2 G_kj . post + d_j = |G_kj|^2   for every frame k and marker j,
// solved by least squares for one common centre and a radius per marker
// (coordinates taken relative to the mean marker for conditioning). The tip
// is then the post seen from the probe, mean_k F_k^-1 post. Sphere fitting
// ignores that the markers form a rigid body, and so is less precise than
// the algebraic method (Yaniv, "Which pivot calibration?", SPIE 2015).
// Refuses, as SolvePivotAlgebraic does, too few frames or too little
// rotation, and a degenerate fit.
PivotResult SolvePivotSphere(const std::vector<PointCloud>& frames,
                             const std::vector<Rigid3>& poses,
                             const PivotOptions& options = {});

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_PIVOT_SPHERE_H_
