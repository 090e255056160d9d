#include "ciscal/solvers/registration/registration_tre.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>

namespace ciscal {
namespace {

using Matrix36 = Eigen::Matrix<double, 3, 6>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

Eigen::Matrix3d Skew(const Vec3& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

// d(point)/d(d_theta, d_t) for a point at `offset` from the centre.
Matrix36 PointJacobian(const Vec3& offset) {
  Matrix36 j;
  j << -Skew(offset), Eigen::Matrix3d::Identity();
  return j;
}

}  // namespace

std::vector<Eigen::Matrix3d> PredictTreCovariances(
    const PointCloud& fixed_fiducials,
    const std::vector<Eigen::Matrix3d>& covariances,
    const std::vector<Eigen::Matrix3d>& weights,
    const PointCloud& fixed_targets) {
  const int n = fixed_fiducials.size();
  CHECK_GE(n, 3);
  CHECK_EQ(static_cast<int>(covariances.size()), n);
  CHECK(weights.empty() || static_cast<int>(weights.size()) == n);
  const Vec3 centre = fixed_fiducials.Centroid();
  Matrix6 h = Matrix6::Zero();
  Matrix6 middle = Matrix6::Zero();
  for (int i = 0; i < n; ++i) {
    const Matrix36 j = PointJacobian(fixed_fiducials.point(i) - centre);
    const Eigen::Matrix3d w =
        weights.empty() ? Eigen::Matrix3d::Identity() : weights[i];
    h += j.transpose() * w * j;
    middle += j.transpose() * w * covariances[i] * w * j;
  }
  const Eigen::LDLT<Matrix6> solver(h);
  CHECK(solver.info() == Eigen::Success && solver.rcond() > 1e-14)
      << "PredictTreCovariances: collinear fiducials";
  const Matrix6 h_inverse = solver.solve(Matrix6::Identity());
  const Matrix6 pose_covariance = h_inverse * middle * h_inverse;
  std::vector<Eigen::Matrix3d> result;
  for (int t = 0; t < fixed_targets.size(); ++t) {
    const Matrix36 j = PointJacobian(fixed_targets.point(t) - centre);
    result.push_back(j * pose_covariance * j.transpose());
  }
  return result;
}

}  // namespace ciscal
