#ifndef CISCAL_CORE_SMOOTH_ERROR_FIELD_H_
#define CISCAL_CORE_SMOOTH_ERROR_FIELD_H_

#include "ciscal/core/point_cloud.h"
#include "ciscal/sim/synthetic.h"

namespace ciscal {

// A smooth random error field of a tracker's volume, fixed for a session:
// a marker at x is measured at x + e(x),
//   e(x) = s sum_m (a_m cos(f_m . x) + b_m sin(f_m . x)),
// with frequencies f_m ~ N(0, I / l^2), coefficients a_m, b_m ~ N(0, I) and
// s = accuracy / sqrt(3 M): as M grows, a Gaussian field with independent
// components of covariance (accuracy^2 / 3) exp(-|x - y|^2 / (2 l^2)), so
// accuracy is its 3D RMS and l its correlation length (the model of
// ciscal/solvers/uncertainty/tracker_error_model.h).
struct SmoothErrorField {
  Eigen::Matrix3Xd frequencies;  // 1/mm, one column per mode
  Eigen::Matrix3Xd cosine;       // a_m
  Eigen::Matrix3Xd sine;         // b_m
  double scale_mm = 0.0;         // s

  Vec3 Displacement(const Vec3& x) const;
};

// Draws a field; `modes` >= 1 (a few hundred make it close to Gaussian).
SmoothErrorField RandomSmoothErrorField(double accuracy_mm, double length_mm,
                                        int modes, Rng* rng);

}  // namespace ciscal

#endif  // CISCAL_CORE_SMOOTH_ERROR_FIELD_H_
