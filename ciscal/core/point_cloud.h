#ifndef CISCAL_CORE_POINT_CLOUD_H_
#define CISCAL_CORE_POINT_CLOUD_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace ciscal {

using Vec3 = Eigen::Vector3d;
// A rigid transform x -> R x + t.
using Rigid3 = Eigen::Isometry3d;

// Builds the rigid transform x -> rotation * x + translation.
Rigid3 MakeRigid(const Eigen::Matrix3d& rotation, const Vec3& translation);

// A set of 3D points stored as the columns of a 3xN matrix (millimetres).
class PointCloud {
 public:
  PointCloud() = default;
  explicit PointCloud(Eigen::Matrix3Xd points) : points_(std::move(points)) {}

  int size() const { return static_cast<int>(points_.cols()); }
  bool empty() const { return points_.cols() == 0; }
  Vec3 point(int i) const { return points_.col(i); }
  const Eigen::Matrix3Xd& points() const { return points_; }

  Vec3 Centroid() const;
  // The points minus their centroid.
  PointCloud Centered() const;
  PointCloud Transformed(const Rigid3& transform) const;

 private:
  Eigen::Matrix3Xd points_;
};

// RMS and maximum of the distances between corresponding points.
struct PointErrors {
  double rms = 0.0;
  double max = 0.0;
};
PointErrors ComparePoints(const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& b);

}  // namespace ciscal

#endif  // CISCAL_CORE_POINT_CLOUD_H_
