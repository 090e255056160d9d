#include "ciscal/solvers/registration/svd_registration.h"

#include <Eigen/SVD>

#include "ciscal/solvers/registration/registration_input.h"

namespace ciscal {

Rigid3 RegisterSvd(const PointCloud& from, const PointCloud& to) {
  const RegistrationMoments moments = ComputeRegistrationMoments(from, to);
  const Vec3& from_centroid = moments.from_centroid;
  const Vec3& to_centroid = moments.to_centroid;
  // Umeyama's orientation, H^T = sum_i b_i a_i^T = U S V^T, R = U D V^T.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(
      moments.cross_covariance.transpose(),
      Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d& u = svd.matrixU();
  const Eigen::Matrix3d& v = svd.matrixV();
  const double reflection = u.determinant() * v.determinant() < 0 ? -1.0 : 1.0;
  const Eigen::Matrix3d rotation =
      u * Eigen::Vector3d(1.0, 1.0, reflection).asDiagonal() * v.transpose();
  return MakeRigid(rotation, to_centroid - rotation * from_centroid);
}

}  // namespace ciscal
