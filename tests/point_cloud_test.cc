#include "ciscal/core/point_cloud.h"

#include <gtest/gtest.h>

namespace ciscal {
namespace {

PointCloud Triangle() {
  Eigen::Matrix3Xd p(3, 3);
  p << 0, 3, 0,  //
      0, 0, 6,   //
      0, 0, 3;
  return PointCloud(p);
}

TEST(PointCloud, CentroidAndCentering) {
  const PointCloud cloud = Triangle();
  EXPECT_TRUE(cloud.Centroid().isApprox(Vec3(1, 2, 1)));
  EXPECT_LT(cloud.Centered().Centroid().norm(), 1e-15);
  EXPECT_EQ(cloud.Centered().size(), 3);
}

TEST(PointCloud, TransformRotatesThenTranslates) {
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix();
  const PointCloud moved = Triangle().Transformed(MakeRigid(r, Vec3(10, 0, 0)));
  // (3, 0, 0) -> rotated (0, 3, 0) -> translated (10, 3, 0).
  EXPECT_TRUE(moved.point(1).isApprox(Vec3(10, 3, 0)));
  EXPECT_TRUE(moved.Centroid().isApprox(r * Vec3(1, 2, 1) + Vec3(10, 0, 0)));
}

TEST(PointCloud, ComparePointsGivesRmsAndMax) {
  Eigen::Matrix3Xd a = Eigen::Matrix3Xd::Zero(3, 2);
  Eigen::Matrix3Xd b = a;
  b(0, 0) = 3.0;
  b(1, 1) = 4.0;
  const PointErrors e = ComparePoints(a, b);
  EXPECT_DOUBLE_EQ(e.max, 4.0);
  EXPECT_DOUBLE_EQ(e.rms, std::sqrt((9.0 + 16.0) / 2.0));
}

}  // namespace
}  // namespace ciscal
