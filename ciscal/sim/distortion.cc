#include "ciscal/sim/distortion.h"

#include <glog/logging.h>

#include <cmath>

namespace ciscal {

Vec3 PolynomialDistortion::Displacement(const Vec3& x) const {
  const Vec3 s = (x - center) / half_size_mm;
  Vec3 displacement = Vec3::Zero();
  for (size_t m = 0; m < exponents.size(); ++m) {
    const Eigen::Vector3i& e = exponents[m];
    displacement += coefficients.col(m) * std::pow(s.x(), e.x()) *
                    std::pow(s.y(), e.y()) * std::pow(s.z(), e.z());
  }
  return displacement;
}

PointCloud PolynomialDistortion::Apply(const PointCloud& cloud) const {
  Eigen::Matrix3Xd points = cloud.points();
  for (int i = 0; i < points.cols(); ++i) {
    points.col(i) += Displacement(points.col(i));
  }
  return PointCloud(std::move(points));
}

PolynomialDistortion RandomPolynomialDistortion(const Vec3& center,
                                                double half_size_mm, int degree,
                                                double strength_mm, Rng* rng) {
  CHECK_GE(degree, 0);
  CHECK_GT(half_size_mm, 0.0);
  PolynomialDistortion distortion;
  distortion.center = center;
  distortion.half_size_mm = half_size_mm;
  for (int p = 0; p <= degree; ++p) {
    for (int q = 0; p + q <= degree; ++q) {
      for (int r = 0; p + q + r <= degree; ++r) {
        distortion.exponents.emplace_back(p, q, r);
      }
    }
  }
  std::normal_distribution<double> normal;
  distortion.coefficients.resize(3, distortion.exponents.size());
  for (int i = 0; i < distortion.coefficients.size(); ++i) {
    distortion.coefficients.data()[i] = normal(*rng);
  }
  double sum_squares = 0.0;
  int count = 0;
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      for (int k = 0; k < 5; ++k) {
        const Vec3 s = Vec3(i, j, k) / 2.0 - Vec3::Ones();
        sum_squares +=
            distortion.Displacement(center + half_size_mm * s).squaredNorm();
        ++count;
      }
    }
  }
  distortion.coefficients *= strength_mm / std::sqrt(sum_squares / count);
  return distortion;
}

PolynomialDistortion RandomFieldDistortion(double strength, double scale_mm,
                                           const Vec3& centre, Rng* rng) {
  CHECK_GT(scale_mm, 0.0);
  PolynomialDistortion field;
  field.center = centre;
  field.half_size_mm = scale_mm;
  field.exponents = {{2, 0, 0}, {0, 2, 0}, {0, 0, 2}, {1, 1, 0}, {0, 1, 1},
                     {1, 0, 1}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  field.coefficients.resize(3, field.exponents.size());
  std::normal_distribution<double> normal;
  for (int i = 0; i < field.coefficients.size(); ++i) {
    field.coefficients.data()[i] = normal(*rng);
  }
  field.coefficients *= strength * scale_mm;
  return field;
}

}  // namespace ciscal
