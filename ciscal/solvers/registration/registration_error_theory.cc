#include "ciscal/solvers/registration/registration_error_theory.h"

#include <glog/logging.h>

#include <Eigen/Eigenvalues>
#include <cmath>

namespace ciscal {

double PredictedFreRms(int num_fiducials, double fle_rms_mm) {
  CHECK_GE(num_fiducials, 3);
  return std::sqrt(1.0 - 2.0 / num_fiducials) * fle_rms_mm;
}

double PredictedTreRms(const PointCloud& fiducials, const Vec3& target,
                       double fle_rms_mm) {
  const int n = fiducials.size();
  CHECK_GE(n, 3);
  const Eigen::Matrix3Xd centred = fiducials.Centered().points();
  const Vec3 r = target - fiducials.Centroid();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> axes(
      centred * centred.transpose());
  double sum = 0.0;
  for (int k = 0; k < 3; ++k) {
    const Vec3 axis = axes.eigenvectors().col(k);
    // Squared distances from the axis through the centroid.
    const double f2 = (centred.colwise().squaredNorm().sum() -
                       (axis.transpose() * centred).squaredNorm()) /
                      n;
    const double d2 = r.squaredNorm() - std::pow(axis.dot(r), 2);
    sum += d2 / f2;
  }
  return fle_rms_mm * std::sqrt((1.0 + sum / 3.0) / n);
}

}  // namespace ciscal
