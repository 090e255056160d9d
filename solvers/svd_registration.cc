#include "solvers/svd_registration.h"

#include <Eigen/SVD>

#include "solvers/registration_input.h"

namespace ciscal {

Rigid3 RegisterSvd(const PointCloud& from, const PointCloud& to) {
  const RegistrationMoments moments = ComputeRegistrationMoments(from, to);
  const Vec3& from_centroid = moments.from_centroid;
  const Vec3& to_centroid = moments.to_centroid;
  const Eigen::Matrix3d& h = moments.cross_covariance;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(
      h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d& u = svd.matrixU();
  const Eigen::Matrix3d& v = svd.matrixV();
  const double reflection = (v * u.transpose()).determinant() < 0 ? -1.0 : 1.0;
  const Eigen::Matrix3d rotation =
      v * Eigen::Vector3d(1.0, 1.0, reflection).asDiagonal() * u.transpose();
  return MakeRigid(rotation, to_centroid - rotation * from_centroid);
}

}  // namespace ciscal
