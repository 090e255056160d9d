#include "ciscal/solvers/registration/registration.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ciscal/core/error.h"
#include "ciscal/sim/synthetic.h"
#include "ciscal/solvers/registration/horn_registration.h"
#include "ciscal/solvers/registration/svd_registration.h"

namespace ciscal {
namespace {

using testing::HasSubstr;

class RegistrationTest : public testing::TestWithParam<RegistrationMethod> {};

TEST_P(RegistrationTest, RecoversRandomTransforms) {
  Rng rng(20261211);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 3 + trial % 20;
    const PointCloud model = RandomPoints(n, 100.0, &rng);
    const Rigid3 truth = RandomRigid(1000.0, &rng);
    const Rigid3 found = Register(GetParam(), model, model.Transformed(truth));
    EXPECT_LT((found.linear() - truth.linear()).norm(), 1e-9) << trial;
    EXPECT_LT((found.translation() - truth.translation()).norm(), 1e-8);
    EXPECT_NEAR(found.linear().determinant(), 1.0, 1e-12);
  }
}

TEST_P(RegistrationTest, NoisyDataGivesRotationNotReflection) {
  // Planar points with heavy noise: the cross-covariance's SVD has
  // det(V U^T) = -1, where a naive SVD returns a reflection.
  Rng rng(3);
  int reflections_avoided = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix3Xd flat = RandomPoints(4, 10.0, &rng).points();
    flat.row(2).setZero();
    const PointCloud model(flat);
    const PointCloud measured =
        AddNoise(model.Transformed(RandomRigid(50.0, &rng)), 8.0, &rng);
    const Eigen::Matrix3d h =
        model.Centered().points() * measured.Centered().points().transpose();
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(
        h, Eigen::ComputeFullU | Eigen::ComputeFullV);
    reflections_avoided +=
        (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0;
    const Rigid3 found = Register(GetParam(), model, measured);
    EXPECT_NEAR(found.linear().determinant(), 1.0, 1e-9);
  }
  EXPECT_GT(reflections_avoided, 0) << "the test never hit the reflection case";
}

TEST_P(RegistrationTest, RefusesDegenerateInput) {
  Eigen::Matrix3Xd line(3, 4);
  line << 0, 1, 2, 3, 0, 2, 4, 6, 0, 0, 0, 0;
  const PointCloud collinear(line);
  EXPECT_THAT([&] { Register(GetParam(), collinear, collinear); },
              testing::ThrowsMessage<InputError>(HasSubstr("collinear")));
  const PointCloud same(Eigen::Matrix3Xd::Ones(3, 4));
  EXPECT_THAT([&] { Register(GetParam(), same, same); },
              testing::ThrowsMessage<InputError>(HasSubstr("identical")));
  Rng rng(1);
  const PointCloud four = RandomPoints(4, 10.0, &rng);
  const PointCloud five = RandomPoints(5, 10.0, &rng);
  EXPECT_THAT([&] { Register(GetParam(), four, five); },
              testing::ThrowsMessage<InputError>(HasSubstr("mismatched")));
  const PointCloud two = RandomPoints(2, 10.0, &rng);
  EXPECT_THAT([&] { Register(GetParam(), two, two); },
              testing::ThrowsMessage<InputError>(HasSubstr("at least 3")));
}

INSTANTIATE_TEST_SUITE_P(Methods, RegistrationTest,
                         testing::Values(RegistrationMethod::kHorn,
                                         RegistrationMethod::kSvd),
                         [](const auto& info) {
                           return std::string(
                               RegistrationMethodName(info.param));
                         });

TEST(Registration, HornAndSvdAgreeUnderNoise) {
  Rng rng(11);
  for (int trial = 0; trial < 100; ++trial) {
    const PointCloud model = RandomPoints(8, 100.0, &rng);
    const PointCloud measured =
        AddNoise(model.Transformed(RandomRigid(500.0, &rng)), 0.5, &rng);
    const Rigid3 horn = RegisterHorn(model, measured);
    const Rigid3 svd = RegisterSvd(model, measured);
    EXPECT_LT((horn.matrix() - svd.matrix()).norm(), 1e-8);
  }
}

TEST(Registration, ParseMethod) {
  EXPECT_EQ(ParseRegistrationMethod("horn"), RegistrationMethod::kHorn);
  EXPECT_EQ(ParseRegistrationMethod("svd"), RegistrationMethod::kSvd);
  EXPECT_THAT([] { ParseRegistrationMethod("icp"); },
              testing::ThrowsMessage<InputError>(HasSubstr("horn, svd")));
}

}  // namespace
}  // namespace ciscal
