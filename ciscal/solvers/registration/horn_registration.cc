#include "ciscal/solvers/registration/horn_registration.h"

#include <Eigen/Eigenvalues>

#include "ciscal/solvers/registration/registration_input.h"

namespace ciscal {

Rigid3 RegisterHorn(const PointCloud& from, const PointCloud& to) {
  const RegistrationMoments moments = ComputeRegistrationMoments(from, to);
  const Vec3& from_centroid = moments.from_centroid;
  const Vec3& to_centroid = moments.to_centroid;
  // S(x, y) = sum_i a_ix b_iy over the centred points.
  const Eigen::Matrix3d& s = moments.cross_covariance;
  const double trace = s.trace();
  Eigen::Matrix4d n;
  n(0, 0) = trace;
  n.block<3, 3>(1, 1) = s + s.transpose() - trace * Eigen::Matrix3d::Identity();
  const Vec3 delta(s(1, 2) - s(2, 1), s(2, 0) - s(0, 2), s(0, 1) - s(1, 0));
  n.block<3, 1>(1, 0) = delta;
  n.block<1, 3>(0, 1) = delta.transpose();
  // Eigenvalues come in increasing order.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> solver(n);
  const Eigen::Vector4d q = solver.eigenvectors().col(3);
  const Eigen::Matrix3d rotation = Eigen::Quaterniond(q[0], q[1], q[2], q[3])
                                       .normalized()
                                       .toRotationMatrix();
  return MakeRigid(rotation, to_centroid - rotation * from_centroid);
}

}  // namespace ciscal
