// The pose model weighted by its residual's covariance in the tool frame
// (ciscal/solvers/uncertainty/pivot_pose_metric.h): the normal equations
// against a dense solve, the metric's shape, and the weighted default against
// the isotropic closed form and a sphere fit on recordings with a 400 mm tip.

#include "ciscal/solvers/uncertainty/pivot_pose_metric.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "ciscal/sim/synthetic_realistic.h"
#include "ciscal/solvers/estimators/pivot_robust.h"
#include "ciscal/solvers/pivot/pivot_algebraic.h"
#include "ciscal/solvers/pivot/pivot_normal_equations.h"
#include "ciscal/solvers/pivot/pivot_sphere.h"
#include "ciscal/solvers/registration/registration.h"
#include "ciscal/solvers/uncertainty/pivot_correlated_covariance.h"

namespace ciscal {
namespace {

struct Recorded {
  RealisticPivotRecording truth;
  std::vector<Rigid3> poses;  // the tracker's: tool definition onto markers
};

Recorded Record(uint64_t seed, double orientation_error_deg = 0.0) {
  RealisticPivotScenario scenario;
  scenario.orientation_error_deg = orientation_error_deg;
  Rng rng(seed);
  Recorded out{GenerateRealisticPivotRecording(scenario, &rng), {}};
  for (const PointCloud& frame : out.truth.recording.frames) {
    out.poses.push_back(Register(RegistrationMethod::kHorn,
                                 out.truth.recording.geometry, frame));
  }
  return out;
}

TEST(PivotMetricNormalEquations, IdentityIsTheIsotropicProblem) {
  const Recorded rec = Record(3);
  PivotNormalEquations isotropic;
  PivotMetricNormalEquations metric(Eigen::Matrix3d::Identity());
  for (size_t k = 0; k < rec.poses.size(); ++k) {
    isotropic.Add(rec.poses[k], 1.0 + k % 3);
    metric.Add(rec.poses[k], 1.0 + k % 3);
  }
  Vec3 tip_i, post_i, tip_m, post_m;
  ASSERT_TRUE(isotropic.Solve(&tip_i, &post_i));
  ASSERT_TRUE(metric.Solve(&tip_m, &post_m));
  EXPECT_LT((tip_i - tip_m).norm(), 1e-8);
  EXPECT_LT((post_i - post_m).norm(), 1e-8);
}

TEST(PivotMetricNormalEquations, SameOptimumAsTheStackedWeightedSystem) {
  const Recorded rec = Record(4);
  const int n = static_cast<int>(rec.poses.size());
  Eigen::Matrix3d s;
  s << 2.0, 0.3, -0.1, 0.0, 0.8, 0.2, 0.0, 0.0, 0.625;
  PivotMetricNormalEquations equations(s);
  Eigen::MatrixXd a(3 * n, 6);
  Eigen::VectorXd b(3 * n);
  for (int k = 0; k < n; ++k) {
    const double w = k % 4 == 0 ? 0.0 : 1.0 + k % 2;
    equations.Add(rec.poses[k], w);
    // sqrt(w) S R^T [R  -I] [tip; post] = -sqrt(w) S R^T p
    const Eigen::Matrix3d rt = rec.poses[k].linear().transpose();
    a.block<3, 3>(3 * k, 0) = std::sqrt(w) * s;
    a.block<3, 3>(3 * k, 3) = -std::sqrt(w) * s * rt;
    b.segment<3>(3 * k) = -std::sqrt(w) * s * rt * rec.poses[k].translation();
  }
  Vec3 tip, post;
  ASSERT_TRUE(equations.Solve(&tip, &post));
  const Eigen::VectorXd dense = a.colPivHouseholderQr().solve(b);
  EXPECT_LT((tip - dense.head<3>()).norm(), 1e-7);
  EXPECT_LT((post - dense.tail<3>()).norm(), 1e-7);
}

TEST(EstimatePoseMetric, DeterminantOneAndPrecisestAlongTheShaft) {
  const Recorded rec = Record(5);
  const SyntheticPivot& truth = rec.truth.recording;
  const Eigen::Matrix3d s =
      EstimatePoseMetric(rec.poses, truth.tip, truth.post);
  EXPECT_NEAR(s.determinant(), 1.0, 1e-9);
  // The largest weight (smallest error) lies along the shaft, the tip's
  // direction: the orientation noise moves the tip across it.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(s.transpose() * s);
  const Vec3 stiffest = eigen.eigenvectors().col(2);
  EXPECT_GT(std::abs(stiffest.dot(truth.tip.normalized())), 0.95);
  EXPECT_GT(eigen.eigenvalues()[2] / eigen.eigenvalues()[0], 10.0);
  // Too few frames, or no residual: the identity.
  const std::vector<Rigid3> few(rec.poses.begin(), rec.poses.begin() + 5);
  EXPECT_TRUE(EstimatePoseMetric(few, truth.tip, truth.post).isIdentity(0.0));
}

// Over seeded recordings with a 400 mm tip (4 markers, 0.1 mm noise), with
// and without correlated orientation error, the weighted default's post
// error is far below the isotropic closed form's and no worse than a sphere
// fitted to the tool origins (which uses only the precise positions), and
// its honest 95% region holds the true post about 95% of the time.
TEST(WeightedPoseModel, BeatsTheIsotropicModelAndMatchesTheSphere) {
  for (double orientation_error_deg : {0.0, 0.1}) {
    double weighted2 = 0.0, closed2 = 0.0, sphere2 = 0.0;
    int covered = 0;
    constexpr int kTrials = 40;
    for (int trial = 0; trial < kTrials; ++trial) {
      const Recorded rec = Record(100 + trial, orientation_error_deg);
      const Vec3& truth = rec.truth.recording.post;
      const RobustPivotEstimate robust =
          EstimatePivotRobustFromPoses(rec.poses);
      EXPECT_FALSE(robust.estimate.pose_metric.isIdentity(0.0));
      weighted2 += (robust.estimate.pivot.post - truth).squaredNorm();
      closed2 += (SolvePivotAlgebraic(rec.poses).post - truth).squaredNorm();
      std::vector<PointCloud> origins;
      for (const Rigid3& pose : rec.poses) {
        origins.push_back(PointCloud(Eigen::Matrix3Xd(pose.translation())));
      }
      sphere2 +=
          (SolvePivotSphere(origins, rec.poses).post - truth).squaredNorm();
      const CorrelatedPivotUncertainty within = PoseModelCorrelatedUncertainty(
          rec.poses, robust.estimate, robust.loss);
      covered +=
          MahalanobisSquared(within.post, robust.estimate.pivot.post - truth) <=
          within.quantile_95;
    }
    SCOPED_TRACE(orientation_error_deg);
    EXPECT_LT(std::sqrt(weighted2), 0.5 * std::sqrt(closed2));
    EXPECT_LT(std::sqrt(weighted2), 1.05 * std::sqrt(sphere2));
    EXPECT_GE(covered, 0.85 * kTrials);
  }
}

}  // namespace
}  // namespace ciscal
