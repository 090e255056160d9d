#include "ciscal/core/point_cloud.h"

#include <glog/logging.h>

#include <cmath>

namespace ciscal {

Rigid3 MakeRigid(const Eigen::Matrix3d& rotation, const Vec3& translation) {
  Rigid3 transform = Rigid3::Identity();
  transform.linear() = rotation;
  transform.translation() = translation;
  return transform;
}

Vec3 PointCloud::Centroid() const {
  CHECK(!empty()) << "centroid of an empty point cloud";
  return points_.rowwise().mean();
}

PointCloud PointCloud::Centered() const {
  return PointCloud(points_.colwise() - Centroid());
}

PointCloud PointCloud::Transformed(const Rigid3& transform) const {
  Eigen::Matrix3Xd moved = transform.linear() * points_;
  moved.colwise() += transform.translation();
  return PointCloud(std::move(moved));
}

PointErrors ComparePoints(const Eigen::Matrix3Xd& a,
                          const Eigen::Matrix3Xd& b) {
  CHECK_EQ(a.cols(), b.cols());
  PointErrors errors;
  if (a.cols() == 0) return errors;
  const Eigen::RowVectorXd distances = (a - b).colwise().norm();
  errors.rms = std::sqrt(distances.squaredNorm() / distances.size());
  errors.max = distances.maxCoeff();
  return errors;
}

}  // namespace ciscal
