#ifndef CISCAL_CORE_SYNTHETIC_DISTORTION_H_
#define CISCAL_CORE_SYNTHETIC_DISTORTION_H_

#include <Eigen/Core>
#include <vector>

#include "core/point_cloud.h"
#include "core/synthetic.h"

namespace ciscal {

// A known, smooth EM field distortion for synthetic data:
//   measured(x) = x + sum_m a_m s_x^p s_y^q s_z^r,
//   s = (x - center) / half_size,
// over the monomials m = (p, q, r) of total degree 0..degree.
struct PolynomialDistortion {
  Vec3 center = Vec3::Zero();
  double half_size_mm = 1.0;
  std::vector<Eigen::Vector3i> exponents;  // (p, q, r) per monomial
  Eigen::Matrix3Xd coefficients;           // a_m (mm), one column each

  Vec3 Displacement(const Vec3& x) const;
  PointCloud Apply(const PointCloud& cloud) const;
};

// Random coefficients, scaled so that the RMS displacement over a 5x5x5 grid
// of the cube center +- half_size_mm is strength_mm.
PolynomialDistortion RandomPolynomialDistortion(const Vec3& center,
                                                double half_size_mm, int degree,
                                                double strength_mm, Rng* rng);

// Distorts every EM measurement of `data` (the calreadings' C and the EM
// pivot frames), then adds isotropic EM noise of em_noise_mm; the truth
// (C_expected, posts) stays as it was. Generate `data` without EM noise.
void DistortEmMeasurements(const PolynomialDistortion& distortion,
                           double em_noise_mm, Rng* rng, Pa1Dataset* data);

}  // namespace ciscal

#endif  // CISCAL_CORE_SYNTHETIC_DISTORTION_H_
