#include "ciscal/solvers/registration/registration_input.h"

#include <gtest/gtest.h>

#include "ciscal/core/error.h"
#include "ciscal/sim/synthetic.h"

namespace ciscal {
namespace {

// The moments straight from their definition, with centred copies.
RegistrationMoments Reference(const PointCloud& from, const PointCloud& to) {
  RegistrationMoments m;
  m.from_centroid = from.Centroid();
  m.to_centroid = to.Centroid();
  m.cross_covariance =
      from.Centered().points() * to.Centered().points().transpose();
  return m;
}

TEST(RegistrationMoments, MatchTheDefinitionAcrossBlockSizes) {
  for (int n : {3, 127, 128, 129, 1000}) {
    Rng rng(n);
    const PointCloud from = RandomPoints(n, 50.0, &rng);
    const PointCloud to =
        AddNoise(from.Transformed(RandomRigid(300.0, &rng)), 1.0, &rng);
    const RegistrationMoments got = ComputeRegistrationMoments(from, to);
    const RegistrationMoments want = Reference(from, to);
    EXPECT_LT((got.from_centroid - want.from_centroid).norm(), 1e-10) << n;
    EXPECT_LT((got.to_centroid - want.to_centroid).norm(), 1e-10) << n;
    EXPECT_LT((got.cross_covariance - want.cross_covariance).norm(),
              1e-12 * want.cross_covariance.norm())
        << n;
  }
}

TEST(RegistrationMoments, StayAccurateFarFromTheOrigin) {
  // A 10 mm marker body 10 km away: naive raw sums would lose every digit.
  Rng rng(3);
  const PointCloud local = RandomPoints(8, 10.0, &rng);
  Eigen::Matrix3Xd far = local.points();
  far.colwise() += Vec3(1e7, -1e7, 1e7);
  const RegistrationMoments got =
      ComputeRegistrationMoments(PointCloud(far), PointCloud(far));
  const RegistrationMoments want = Reference(local, local);
  EXPECT_LT((got.cross_covariance - want.cross_covariance).norm(),
            1e-6 * want.cross_covariance.norm());
}

TEST(RegistrationMoments, RefuseNearlyCollinearPoints) {
  Eigen::Matrix3Xd line(3, 5);
  line << 0, 1, 2, 3, 4, 0, 2, 4, 6, 8, 0, 0, 0, 0, 1e-9;
  EXPECT_THROW(ComputeRegistrationMoments(PointCloud(line), PointCloud(line)),
               InputError);
  line(2, 4) = 1e-3;  // now a thin but real triangle fan
  EXPECT_NO_THROW(
      ComputeRegistrationMoments(PointCloud(line), PointCloud(line)));
}

}  // namespace
}  // namespace ciscal
