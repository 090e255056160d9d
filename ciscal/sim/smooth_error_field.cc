#include "ciscal/sim/smooth_error_field.h"

#include <glog/logging.h>

#include <cmath>

namespace ciscal {

Vec3 SmoothErrorField::Displacement(const Vec3& x) const {
  const Eigen::RowVectorXd phase = x.transpose() * frequencies;
  return scale_mm * (cosine * phase.array().cos().matrix().transpose() +
                     sine * phase.array().sin().matrix().transpose());
}

SmoothErrorField RandomSmoothErrorField(double accuracy_mm, double length_mm,
                                        int modes, Rng* rng) {
  CHECK_GE(modes, 1);
  CHECK_GT(length_mm, 0.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  SmoothErrorField field;
  field.frequencies.resize(3, modes);
  field.cosine.resize(3, modes);
  field.sine.resize(3, modes);
  for (int m = 0; m < modes; ++m) {
    for (int i = 0; i < 3; ++i)
      field.frequencies(i, m) = normal(*rng) / length_mm;
    for (int i = 0; i < 3; ++i) field.cosine(i, m) = normal(*rng);
    for (int i = 0; i < 3; ++i) field.sine(i, m) = normal(*rng);
  }
  field.scale_mm = accuracy_mm / std::sqrt(3.0 * modes);
  return field;
}

}  // namespace ciscal
