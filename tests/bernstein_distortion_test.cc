// The Bernstein distortion model and its application, on hand-made data.

#include "ciscal/solvers/distortion/bernstein_distortion.h"

#include <gtest/gtest.h>

#include "ciscal/sim/synthetic.h"
#include "ciscal/solvers/distortion/distortion_correction.h"

namespace ciscal {
namespace {

const Box3 kBox{Vec3(-10.0, 0.0, 5.0), Vec3(30.0, 20.0, 65.0)};

TEST(BernsteinDistortionTest, BasisIsAPartitionOfUnityInsideAndOutside) {
  Rng rng(11);
  // Partly outside, where the terms grow to ~1e3 and cancel: hence 1e-8.
  const PointCloud points = RandomPoints(50, 80.0, &rng);
  for (int degree = 0; degree <= 5; ++degree) {
    const Eigen::MatrixXd design =
        BernsteinDesignMatrix(kBox, degree, points.points());
    ASSERT_EQ(design.cols(), (degree + 1) * (degree + 1) * (degree + 1));
    EXPECT_LT((design.rowwise().sum().array() - 1.0).abs().maxCoeff(), 1e-8)
        << "degree " << degree;
  }
}

TEST(BernsteinDistortionTest, NoCoefficientsIsTheIdentity) {
  Rng rng(12);
  const PointCloud points = RandomPoints(10, 50.0, &rng);
  const BernsteinDistortion identity{kBox, 0, {}};
  EXPECT_EQ(identity.Correct(points.points()), points.points());
}

TEST(BernsteinDistortionTest, ReproducesAPolynomialOfItsDegreeExactly) {
  // A quadratic displacement lies in the degree-2 tensor-product space, so
  // an almost unregularised fit reproduces it, also when extrapolating.
  Rng rng(13);
  const auto displace = [](const Eigen::Matrix3Xd& x) {
    Eigen::Matrix3Xd d(3, x.cols());
    d.row(0) = 0.002 * x.row(1).cwiseProduct(x.row(2)).array() + 1.0;
    d.row(1) = 0.001 * x.row(0).array().square();
    d.row(2) = 0.03 * x.row(0) - 0.02 * x.row(2);
    return d;
  };
  const Eigen::Matrix3Xd unit =
      (RandomPoints(200, 1.0, &rng).points().array() + 1.0) / 2.0;
  const Eigen::Matrix3Xd inside =
      kBox.min.replicate(1, 200) + (kBox.max - kBox.min).asDiagonal() * unit;
  const Eigen::Matrix3Xd expected = inside + displace(inside);
  const BernsteinDistortion model{
      kBox, 2,
      SolveBernsteinDistortion(
          BernsteinNormalEquations(kBox, 2, inside, expected), {1e-12})[0]};
  EXPECT_EQ(model.NumCoefficients(), 27 * 3);
  const Eigen::Matrix3Xd far = RandomPoints(20, 60.0, &rng).points();
  EXPECT_LT((model.Correct(far) - far - displace(far)).cwiseAbs().maxCoeff(),
            1e-6);
}

TEST(BernsteinDistortionTest, NormalEquationsAddOverFrames) {
  Rng rng(14);
  const Eigen::Matrix3Xd a = RandomPoints(9, 20.0, &rng).points();
  const Eigen::Matrix3Xd b = RandomPoints(9, 20.0, &rng).points();
  Eigen::Matrix3Xd both(3, 18);
  both << a, b;
  DistortionNormalEquations sum = BernsteinNormalEquations(kBox, 2, a, b);
  sum += BernsteinNormalEquations(kBox, 2, b, a);
  Eigen::Matrix3Xd swapped(3, 18);
  swapped << b, a;
  const DistortionNormalEquations direct =
      BernsteinNormalEquations(kBox, 2, both, swapped);
  EXPECT_EQ(sum.num_points, 18);
  EXPECT_LT((sum.gram - direct.gram).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((sum.rhs - direct.rhs).cwiseAbs().maxCoeff(), 1e-9);
  sum -= BernsteinNormalEquations(kBox, 2, b, a);
  const DistortionNormalEquations first =
      BernsteinNormalEquations(kBox, 2, a, b);
  EXPECT_EQ(sum.num_points, 9);
  EXPECT_LT((sum.gram - first.gram).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((sum.rhs - first.rhs).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(DistortionCorrectionTest, CountsPointsOutsideTheBoxOnce) {
  BernsteinDistortion shift{kBox, 0, Eigen::MatrixX3d(1, 3)};
  shift.coefficients << 1.0, -2.0, 0.5;  // degree 0: a constant shift
  Eigen::Matrix3Xd a(3, 2), b(3, 1);
  a << 0.0, 33.0,  // inside; 3 mm beyond max x
      10.0, 10.0,  //
      30.0, 30.0;
  b << -14.0, -4.0, 70.0;  // 4, 4 and 5 mm beyond the box: sqrt(57)
  const CorrectedFrames result =
      CorrectDistortion(shift, {PointCloud(a), PointCloud(b)});
  EXPECT_EQ(result.num_points, 3);
  EXPECT_EQ(result.num_outside, 2);
  EXPECT_NEAR(result.max_outside_mm, std::sqrt(57.0), 1e-12);
  ASSERT_EQ(result.frames.size(), 2u);
  EXPECT_EQ(result.frames[1].point(0), Vec3(-13.0, -6.0, 70.5));
}

}  // namespace
}  // namespace ciscal
