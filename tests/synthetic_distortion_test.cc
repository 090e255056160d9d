// The synthetic polynomial EM distortion: its scaling and how it is applied.

#include <gtest/gtest.h>

#include <cmath>

#include "ciscal/sim/synthetic.h"

namespace ciscal {
namespace {

TEST(SyntheticDistortionTest, RmsDisplacementOverTheCubeIsTheStrength) {
  Rng rng(51);
  const Vec3 center(300.0, 200.0, 100.0);
  const PolynomialDistortion distortion =
      RandomPolynomialDistortion(center, 250.0, 3, 2.5, &rng);
  EXPECT_EQ(distortion.exponents.size(), 20u);  // monomials of degree <= 3
  double sum_squares = 0.0;
  for (int i = 0; i < 125; ++i) {
    const Vec3 s = Vec3(i / 25, (i / 5) % 5, i % 5) / 2.0 - Vec3::Ones();
    sum_squares += distortion.Displacement(center + 250.0 * s).squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(sum_squares / 125), 2.5, 1e-9);
}

TEST(SyntheticDistortionTest, DistortsOnlyTheEmMeasurements) {
  Rng rng(52);
  const Pa1Dataset clean = GeneratePa1Dataset({}, &rng);
  const PolynomialDistortion distortion =
      RandomPolynomialDistortion(Vec3(300, 300, 300), 200.0, 2, 3.0, &rng);
  Pa1Dataset data = clean;
  DistortEmMeasurements(distortion, 0.0, &rng, &data);
  for (size_t k = 0; k < data.calreadings.size(); ++k) {
    const PointCloud& c = clean.calreadings[k].object_em;
    EXPECT_EQ(data.calreadings[k].object_em.points(),
              distortion.Apply(c).points());
    EXPECT_EQ(data.calreadings[k].object_optical.points(),
              clean.calreadings[k].object_optical.points());
    EXPECT_GT(
        ComparePoints(data.calreadings[k].object_em.points(), c.points()).rms,
        0.1);
  }
  for (size_t k = 0; k < data.empivot.frames.size(); ++k) {
    const Vec3 g = clean.empivot.frames[k].point(0);
    EXPECT_EQ(data.empivot.frames[k].point(0), g + distortion.Displacement(g));
  }
  EXPECT_EQ(data.truth.em_post, clean.truth.em_post);
}

}  // namespace
}  // namespace ciscal
