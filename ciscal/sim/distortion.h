#ifndef CISCAL_SIM_DISTORTION_H_
#define CISCAL_SIM_DISTORTION_H_

#include <Eigen/Core>
#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/sim/random.h"

namespace ciscal {

// The one model of a known, smooth EM field distortion for synthetic data:
//   measured(x) = x + sum_m a_m s_x^p s_y^q s_z^r,
//   s = (x - center) / half_size,
// over a set of monomials m = (p, q, r); no monomials, no distortion. The
// same for every frame: a bias, not noise.
struct PolynomialDistortion {
  Vec3 center = Vec3::Zero();
  double half_size_mm = 1.0;
  std::vector<Eigen::Vector3i> exponents;  // (p, q, r) per monomial
  Eigen::Matrix3Xd coefficients;           // a_m (mm), one column each

  bool empty() const { return exponents.empty(); }
  Vec3 Displacement(const Vec3& x) const;
  PointCloud Apply(const PointCloud& cloud) const;
};

// Every monomial of total degree 0..degree, with random coefficients scaled
// so that the RMS displacement over a 5x5x5 grid of the cube center +-
// half_size_mm is strength_mm (the distortion sweep's model).
PolynomialDistortion RandomPolynomialDistortion(const Vec3& center,
                                                double half_size_mm, int degree,
                                                double strength_mm, Rng* rng);

// A quadratic field like the error maps of EM trackers, zero at the centre
// and growing smoothly outwards (MarkerNoiseModel::distortion): the
// monomials u_x^2, u_y^2, u_z^2, u_x u_y, u_y u_z, u_z u_x, u_x, u_y, u_z of
// u = (x - centre) / scale_mm, with coefficients strength * scale_mm times
// standard normal draws. `strength` is relative, like the course's
// "distortion 0.01".
PolynomialDistortion RandomFieldDistortion(double strength, double scale_mm,
                                           const Vec3& centre, Rng* rng);

}  // namespace ciscal

#endif  // CISCAL_SIM_DISTORTION_H_
