#ifndef CISCAL_SOLVERS_HORN_REGISTRATION_H_
#define CISCAL_SOLVERS_HORN_REGISTRATION_H_

#include "ciscal/core/point_cloud.h"

namespace ciscal {

// Least-squares rigid registration by unit quaternions:
//   min_{R,t} sum_i |R a_i + t - b_i|^2,
// the rotation being the eigenvector of the largest eigenvalue of Horn's
// symmetric 4x4 matrix built from the centred cross-covariance.
// B. K. P. Horn, "Closed-form solution of absolute orientation using unit
// quaternions", J. Opt. Soc. Am. A 4(4), 1987.
// Throws InputError on mismatched, too few or collinear points.
Rigid3 RegisterHorn(const PointCloud& from, const PointCloud& to);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_HORN_REGISTRATION_H_
