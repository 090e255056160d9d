#ifndef CISCAL_SOLVERS_REGISTRATION_ERROR_TERM_H_
#define CISCAL_SOLVERS_REGISTRATION_ERROR_TERM_H_

#include <ceres/autodiff_cost_function.h>
#include <ceres/rotation.h>

#include <Eigen/Core>

#include "ciscal/core/point_cloud.h"

namespace ciscal {

// One correspondence of a rigid registration, whitened:
//   r = S (R(q) a + t - b),
// q a quaternion [w, x, y, z] (QuaternionManifold), t a translation, S the
// point's square-root information (identity for plain least squares).
class RegistrationErrorTerm {
 public:
  RegistrationErrorTerm(const Vec3& from, const Vec3& to,
                        const Eigen::Matrix3d& sqrt_information)
      : from_(from), to_(to), sqrt_information_(sqrt_information) {}

  template <typename T>
  bool operator()(const T* const rotation, const T* const translation,
                  T* residual) const {
    const T from[3] = {T(from_[0]), T(from_[1]), T(from_[2])};
    T rotated[3];
    ceres::QuaternionRotatePoint(rotation, from, rotated);
    Eigen::Matrix<T, 3, 1> error;
    for (int i = 0; i < 3; ++i) {
      error[i] = rotated[i] + translation[i] - T(to_[i]);
    }
    Eigen::Map<Eigen::Matrix<T, 3, 1>> r(residual);
    r = sqrt_information_.cast<T>() * error;
    return true;
  }

  static ceres::CostFunction* Create(const Vec3& from, const Vec3& to,
                                     const Eigen::Matrix3d& sqrt_information) {
    return new ceres::AutoDiffCostFunction<RegistrationErrorTerm, 3, 4, 3>(
        new RegistrationErrorTerm(from, to, sqrt_information));
  }

 private:
  const Vec3 from_;
  const Vec3 to_;
  const Eigen::Matrix3d sqrt_information_;
};

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_REGISTRATION_ERROR_TERM_H_
