#include "ciscal/solvers/uncertainty/pivot_crlb.h"

#include <gtest/gtest.h>

#include "ciscal/sim/synthetic.h"
#include "ciscal/solvers/pivot/pivot_algebraic.h"
#include "ciscal/solvers/pivot/probe_poses.h"

namespace ciscal {
namespace {

SyntheticPivot Recording(uint64_t seed, double sigma = 0.0) {
  Rng rng(seed);
  PivotScenario scenario;
  scenario.noise_sigma_mm = sigma;
  return GeneratePivotRecording(scenario, &rng);
}

// The post block of the inverse Fisher information in another gauge: the
// parameters (R_k for k >= 1, h_j = g_j - tip, post) with R_0 held fixed,
// which makes the information regular; Jacobians by central differences.
Eigen::Matrix3d GaugeFixedNumericBound(const SyntheticPivot& rec,
                                       double sigma) {
  const int frames = static_cast<int>(rec.poses.size());
  const int markers = rec.geometry.size();
  const int n = 3 * (frames - 1) + 3 * markers + 3;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  for (int j = 0; j < markers; ++j) {
    x.segment<3>(3 * (frames - 1) + 3 * j) = rec.geometry.point(j) - rec.tip;
  }
  x.tail<3>() = rec.post;
  const auto model = [&](const Eigen::VectorXd& p, int k, int j) {
    Eigen::Matrix3d r = rec.poses[k].linear();
    if (k > 0) {
      const Vec3 w = p.segment<3>(3 * (k - 1));
      if (w.norm() > 0) r = r * Eigen::AngleAxisd(w.norm(), w.normalized());
    }
    return Vec3(r * p.segment<3>(3 * (frames - 1) + 3 * j) + p.tail<3>());
  };
  Eigen::MatrixXd information = Eigen::MatrixXd::Zero(n, n);
  constexpr double kStep = 1e-6;
  for (int k = 0; k < frames; ++k) {
    for (int j = 0; j < markers; ++j) {
      Eigen::MatrixXd jac(3, n);
      for (int i = 0; i < n; ++i) {
        Eigen::VectorXd plus = x, minus = x;
        plus[i] += kStep;
        minus[i] -= kStep;
        jac.col(i) = (model(plus, k, j) - model(minus, k, j)) / (2 * kStep);
      }
      information += jac.transpose() * jac / (sigma * sigma);
    }
  }
  return information.inverse().bottomRightCorner<3, 3>();
}

TEST(PivotCrlb, MatchesAGaugeFixedNumericBound) {
  const SyntheticPivot rec = Recording(11);
  const Eigen::Matrix3d bound =
      PivotPostCrlb(rec.poses, rec.geometry, rec.tip, Vec3::Constant(0.5));
  const Eigen::Matrix3d numeric = GaugeFixedNumericBound(rec, 0.5);
  EXPECT_LT((bound - numeric).norm(), 1e-5 * numeric.norm()) << bound << "\n\n"
                                                             << numeric;
}

TEST(PivotCrlb, ScalesWithSigmaSquared) {
  const SyntheticPivot rec = Recording(12);
  const Eigen::Matrix3d a =
      PivotPostCrlb(rec.poses, rec.geometry, rec.tip, Vec3::Constant(0.1));
  const Eigen::Matrix3d b =
      PivotPostCrlb(rec.poses, rec.geometry, rec.tip, Vec3::Constant(0.3));
  EXPECT_LT((b - 9.0 * a).norm(), 1e-9 * b.norm());
  // So its root trace, the RMSE bound, is linear in sigma.
  EXPECT_NEAR(std::sqrt(b.trace()), 3.0 * std::sqrt(a.trace()), 1e-9);
}

TEST(PivotCrlb, DoesNotDependOnTheProbeFrame) {
  const SyntheticPivot rec = Recording(13);
  Rng rng(5);
  const Rigid3 q = RandomRigid(30.0, &rng);
  std::vector<Rigid3> moved;
  for (const Rigid3& pose : rec.poses) moved.push_back(pose * q.inverse());
  const Vec3 sigma(0.2, 0.3, 0.5);
  const Eigen::Matrix3d a =
      PivotPostCrlb(rec.poses, rec.geometry, rec.tip, sigma);
  const Eigen::Matrix3d b =
      PivotPostCrlb(moved, rec.geometry.Transformed(q), q * rec.tip, sigma);
  EXPECT_LT((a - b).norm(), 1e-8 * a.norm());
}

TEST(PivotCrlb, MoreFramesTightenTheBound) {
  const SyntheticPivot rec = Recording(14);
  const std::vector<Rigid3> half(rec.poses.begin(), rec.poses.begin() + 6);
  const Vec3 sigma = Vec3::Constant(0.5);
  EXPECT_LT(PivotPostCrlb(rec.poses, rec.geometry, rec.tip, sigma).trace(),
            PivotPostCrlb(half, rec.geometry, rec.tip, sigma).trace());
}

TEST(PivotCrlb, TheAlgebraicMethodDoesNotBeatTheBound) {
  constexpr double kSigma = 0.5;
  constexpr int kTrials = 300;
  double sum_error2 = 0.0, sum_bound = 0.0;
  for (int t = 0; t < kTrials; ++t) {
    const SyntheticPivot rec = Recording(1000 + t, kSigma);
    const PivotResult pivot = SolvePivotAlgebraic(
        EstimateProbePoses(rec.frames, RegistrationMethod::kHorn).poses);
    sum_error2 += (pivot.post - rec.post).squaredNorm();
    sum_bound +=
        PivotPostCrlb(rec.poses, rec.geometry, rec.tip, Vec3::Constant(kSigma))
            .trace();
  }
  const double ratio = std::sqrt(sum_error2 / sum_bound);
  EXPECT_GT(ratio, 1.0);
  // And it is not absurdly far from it either (measured about 1.7).
  EXPECT_LT(ratio, 3.0);
}

}  // namespace
}  // namespace ciscal
