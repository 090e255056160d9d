// The pivot calibration methods against each other on seeded synthetic
// recordings (the simulation: 6 markers, 12 frames, +-30 degrees).

#include <ceres/manifold.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>

#include "ciscal/core/error.h"
#include "ciscal/sim/synthetic.h"
#include "ciscal/solvers/estimators/pivot_joint.h"
#include "ciscal/solvers/estimators/pivot_pose_refine.h"
#include "ciscal/solvers/methods/pivot_methods.h"
#include "ciscal/solvers/pivot/pivot_algebraic.h"
#include "ciscal/solvers/pivot/pivot_error_terms.h"
#include "ciscal/solvers/pivot/probe_poses.h"
#include "ciscal/solvers/uncertainty/pivot_algebraic_uncertainty.h"
#include "tests/jacobian_check.h"

namespace ciscal {
namespace {

using testing::HasSubstr;

SyntheticPivot Record(uint64_t seed, double sigma_mm,
                      double outlier_fraction = 0.0) {
  Rng rng(seed);
  PivotScenario scenario;
  scenario.noise_sigma_mm = sigma_mm;
  scenario.outlier_fraction = outlier_fraction;
  return GeneratePivotRecording(scenario, &rng);
}

// A recording with the closed-form chain's stages: Horn poses, algebraic pivot.
struct ClosedForm {
  SyntheticPivot rec;
  ProbePoses probe;
  PivotResult algebraic;
};

ClosedForm SolveClosedForm(uint64_t seed, double sigma_mm) {
  ClosedForm c;
  c.rec = Record(seed, sigma_mm);
  c.probe = EstimateProbePoses(c.rec.frames, RegistrationMethod::kHorn);
  c.algebraic = SolvePivotAlgebraic(c.probe.poses);
  return c;
}

// The true tip in the PA1 probe frame of the recording (origin at the first
// frame's marker centroid, axes the tracker's in the first frame).
Vec3 TrueTipInProbeFrame(const SyntheticPivot& rec) {
  return rec.poses[0].linear() * (rec.tip - rec.geometry.Centroid());
}

TEST(PivotPoseRefine, LeastSquaresIsTheAlgebraicSolution) {
  for (uint64_t seed : {1, 2, 3}) {
    SCOPED_TRACE(seed);
    const ClosedForm c = SolveClosedForm(seed, 0.5);
    const ProbePoses& probe = c.probe;
    const PivotResult& algebraic = c.algebraic;
    PivotResult start = algebraic;
    start.tip += Vec3(5.0, -3.0, 10.0);
    start.post += Vec3(-4.0, 2.0, 1.0);
    const PivotEstimate refined = RefinePivotPoses(probe.poses, start);
    ASSERT_TRUE(refined.solver.usable) << refined.solver.report;
    EXPECT_GT(refined.solver.iterations, 0);
    EXPECT_LT((refined.pivot.post - algebraic.post).norm(),
              1e-9 * algebraic.post.norm());
    EXPECT_LT((refined.pivot.tip - algebraic.tip).norm(),
              1e-9 * algebraic.tip.norm());
    EXPECT_NEAR(refined.pivot.rms_mm, algebraic.rms_mm, 1e-9);
    EXPECT_TRUE(refined.rejected_frames.empty());
    // Same problem, same first-order covariance sigma^2 (A^T A)^-1.
    const PivotEstimate closed_form =
        AlgebraicPivotUncertainty(probe.poses, algebraic);
    EXPECT_NEAR(refined.noise_sigma_mm, closed_form.noise_sigma_mm, 1e-9);
    ASSERT_TRUE(refined.post.valid && closed_form.post.valid);
    EXPECT_TRUE(
        refined.post.covariance.isApprox(closed_form.post.covariance, 1e-6));
    EXPECT_TRUE(
        refined.tip.covariance.isApprox(closed_form.tip.covariance, 1e-6));
  }
}

TEST(PivotAlgebraicUncertainty, UsesAGivenNoiseLevel) {
  const ClosedForm c = SolveClosedForm(4, 0.5);
  const ProbePoses& probe = c.probe;
  const PivotResult& algebraic = c.algebraic;
  const PivotEstimate estimated =
      AlgebraicPivotUncertainty(probe.poses, algebraic);
  const PivotEstimate given =
      AlgebraicPivotUncertainty(probe.poses, algebraic, 2.0);
  EXPECT_TRUE(estimated.noise_estimated);
  EXPECT_FALSE(given.noise_estimated);
  EXPECT_EQ(given.noise_sigma_mm, 2.0);
  const double ratio = 2.0 / estimated.noise_sigma_mm;
  EXPECT_TRUE(given.post.sigma_mm.isApprox(ratio * estimated.post.sigma_mm));
}

TEST(PivotPoseRefine, NoCovarianceWhenRotationsShareOneAxis) {
  // Spinning about one axis leaves the tip's position along it free: J^T J
  // is singular and the covariance is reported as unavailable, not made up.
  std::vector<Rigid3> poses;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Matrix3d spin =
        Eigen::AngleAxisd(0.3 * k, Vec3::UnitZ()).toRotationMatrix();
    poses.push_back(MakeRigid(spin, Vec3(200.0, 200.0, 50.0)));
  }
  PivotResult start;
  start.tip = Vec3(1.0, 2.0, -100.0);
  start.post = Vec3(201.0, 202.0, 10.0);
  const PivotEstimate refined = RefinePivotPoses(poses, start);
  EXPECT_FALSE(refined.post.valid);
  EXPECT_FALSE(refined.tip.valid);
}

TEST(PivotRefinements, UseAGivenNoiseLevel) {
  const ClosedForm c = SolveClosedForm(9, 0.5);
  for (const char* id : {"pose", "markers"}) {
    SCOPED_TRACE(id);
    const PivotMethodInfo& method = FindPivotMethod(id);
    PivotCalibrationOptions given;
    given.refine.noise_sigma_mm = 0.5;
    const PivotEstimate estimated = EstimatePivot(method, c.rec.frames);
    const PivotEstimate fixed = EstimatePivot(method, c.rec.frames, given);
    EXPECT_TRUE(estimated.noise_estimated);
    EXPECT_FALSE(fixed.noise_estimated);
    EXPECT_EQ(fixed.noise_sigma_mm, 0.5);
    EXPECT_TRUE(fixed.post.sigma_mm.isApprox(
        0.5 / estimated.noise_sigma_mm * estimated.post.sigma_mm, 1e-6));
  }
  // The marker model's estimate of the marker noise is close to the truth.
  const PivotEstimate joint =
      EstimatePivot(FindPivotMethod("markers"), c.rec.frames);
  EXPECT_NEAR(joint.noise_sigma_mm, 0.5, 0.1);
}

TEST(PivotJoint, ExactOnNoiseFreeMarkersWithThePa1Gauge) {
  const SyntheticPivot rec = Record(5, 0.0);
  const PivotEstimate joint =
      EstimatePivot(FindPivotMethod("markers"), rec.frames);
  ASSERT_TRUE(joint.solver.usable) << joint.solver.report;
  EXPECT_LT((joint.pivot.post - rec.post).norm(), 1e-6);
  EXPECT_LT((joint.pivot.tip - TrueTipInProbeFrame(rec)).norm(), 1e-6);
  EXPECT_LT(joint.pivot.rms_mm, 1e-6);
  // The gauge: first frame's axes, origin at the markers' centroid.
  EXPECT_TRUE(joint.poses[0].linear().isApprox(Eigen::Matrix3d::Identity()));
  EXPECT_LT(joint.geometry.Centroid().norm(), 1e-9);
  for (size_t k = 0; k < rec.frames.size(); ++k) {
    EXPECT_LT((joint.poses[k] * joint.pivot.tip - joint.pivot.post).norm(),
              1e-9);
  }
}

TEST(PivotJoint, ResultDoesNotDependOnTheInitialProbeFrame) {
  const ClosedForm c = SolveClosedForm(6, 0.5);
  const SyntheticPivot& rec = c.rec;
  const ProbePoses& probe = c.probe;
  const PivotResult& algebraic = c.algebraic;
  // The same initial estimate expressed in a probe frame turned by Q and
  // shifted by d: g' = Q g + d, tip' = Q tip + d, F_k' = F_k (Q, d)^-1.
  const Rigid3 change =
      MakeRigid(Eigen::AngleAxisd(0.7, Vec3(1.0, -1.0, 2.0).normalized())
                    .toRotationMatrix(),
                Vec3(30.0, -20.0, 10.0));
  ProbePoses moved;
  moved.geometry = probe.geometry.Transformed(change);
  for (const Rigid3& pose : probe.poses) {
    moved.poses.push_back(pose * change.inverse());
  }
  PivotResult moved_initial = algebraic;
  moved_initial.tip = change * algebraic.tip;
  const PivotEstimate a = RefinePivotJoint(rec.frames, probe, algebraic);
  const PivotEstimate b = RefinePivotJoint(rec.frames, moved, moved_initial);
  EXPECT_LT((a.pivot.post - b.pivot.post).norm(), 1e-6);
  EXPECT_LT((a.pivot.tip - b.pivot.tip).norm(), 1e-6);
  EXPECT_TRUE(a.post.covariance.isApprox(b.post.covariance, 1e-4));
}

TEST(PivotJoint, RedescendingLossKeepsTheCovariance) {
  // Tukey gives slipped frames a zero Jacobian; their rotations must not
  // make the post's covariance singular.
  const SyntheticPivot rec = Record(12, 0.1, 0.2);
  PivotCalibrationOptions options;
  options.refine.loss = {LossType::kTukey, 2.0, 1.0};
  const PivotEstimate joint =
      EstimatePivot(FindPivotMethod("markers"), rec.frames, options);
  EXPECT_EQ(joint.rejected_frames, rec.outlier_frames);
  ASSERT_TRUE(joint.post.valid);
  EXPECT_LT(MahalanobisSquared(joint.post, joint.pivot.post - rec.post),
            kChiSquare3Dof95 * 3.0);
}

TEST(PivotRefinements, RefuseALossThatRejectsAlmostEveryFrame) {
  const SyntheticPivot rec = Record(13, 0.5);
  PivotCalibrationOptions options;
  options.refine.loss = {LossType::kTukey, 0.01, 1.0};
  for (const char* id : {"pose", "markers"}) {
    SCOPED_TRACE(id);
    EXPECT_THAT(
        [&] { EstimatePivot(FindPivotMethod(id), rec.frames, options); },
        testing::ThrowsMessage<InputError>(
            HasSubstr("tukey loss with scale 0.01 mm rejected 12 of 12 frames, "
                      "leaving fewer than 3")));
  }
}

TEST(PivotJoint, RefusesFramesWithADifferentMarkerCount) {
  ClosedForm c = SolveClosedForm(7, 0.1);
  c.rec.frames[4] = PointCloud(c.rec.frames[4].points().leftCols(5));
  EXPECT_THAT([&] { RefinePivotJoint(c.rec.frames, c.probe, c.algebraic); },
              testing::ThrowsMessage<InputError>(
                  HasSubstr("frame 4 has 5 markers, the probe 6")));
}

// Post errors and 95%-ellipsoid coverage of every method over seeded trials.
struct MonteCarlo {
  double post_rmse[3] = {0.0, 0.0, 0.0};  // indexed by kMethodIds
  int covered[3] = {0, 0, 0};
  int exact_rejections[3] = {0, 0, 0};
  int trials = 0;
};

constexpr const char* kMethodIds[3] = {"algebraic", "pose", "markers"};
constexpr int kAlgebraic = 0;
constexpr int kPose = 1;
constexpr int kMarkers = 2;

MonteCarlo RunTrials(uint64_t first_seed, int trials, double sigma_mm,
                     double outlier_fraction, const LossOptions& pose_loss,
                     const LossOptions& marker_loss) {
  MonteCarlo mc;
  mc.trials = trials;
  for (int trial = 0; trial < trials; ++trial) {
    const SyntheticPivot rec =
        Record(first_seed + trial, sigma_mm, outlier_fraction);
    for (int m = 0; m < 3; ++m) {
      PivotCalibrationOptions options;
      options.refine.loss = m == kMarkers ? marker_loss : pose_loss;
      const PivotEstimate estimate =
          EstimatePivot(FindPivotMethod(kMethodIds[m]), rec.frames, options);
      const Vec3 error = estimate.pivot.post - rec.post;
      mc.post_rmse[m] += error.squaredNorm();
      mc.covered[m] +=
          estimate.post.valid &&
          MahalanobisSquared(estimate.post, error) <= kChiSquare3Dof95;
      mc.exact_rejections[m] += estimate.rejected_frames == rec.outlier_frames;
    }
  }
  for (double& rmse : mc.post_rmse) rmse = std::sqrt(rmse / trials);
  return mc;
}

const MonteCarlo& GaussianTrials() {
  // Seeds 1..200, sigma 0.5 mm, least squares.
  static const MonteCarlo mc = RunTrials(1, 200, 0.5, 0.0, {}, {});
  return mc;
}

TEST(PivotMethods, JointModelHasTheLowestPostErrorUnderGaussianNoise) {
  const MonteCarlo& mc = GaussianTrials();
  std::printf(
      "seeds 1..200, sigma 0.5 mm: post RMSE algebraic %.3f, pose %.3f, "
      "markers %.3f mm, ratio algebraic/markers %.2f\n",
      mc.post_rmse[kAlgebraic], mc.post_rmse[kPose], mc.post_rmse[kMarkers],
      mc.post_rmse[kAlgebraic] / mc.post_rmse[kMarkers]);
  EXPECT_LT(mc.post_rmse[kMarkers], mc.post_rmse[kAlgebraic]);
  EXPECT_NEAR(mc.post_rmse[kPose], mc.post_rmse[kAlgebraic], 1e-6);
}

TEST(PivotMethods, JointModelEllipsoidIsCalibrated) {
  const MonteCarlo& mc = GaussianTrials();
  std::printf(
      "95%% ellipsoid coverage of the post over %d trials: "
      "algebraic %d, pose %d, markers %d\n",
      mc.trials, mc.covered[kAlgebraic], mc.covered[kPose],
      mc.covered[kMarkers]);
  EXPECT_GE(mc.covered[kMarkers], 180);  // 90%
  EXPECT_LE(mc.covered[kMarkers], 196);  // 98%
}

TEST(PivotMethods, RobustLossRemovesSlippedFramesAndReportsThem) {
  // 20% of 12 frames slipped by 5-20 mm, seeds 1001..1100. At 0.1 mm
  // marker noise; at 0.5 mm the outlier-free post error (about 1.8 mm RMSE
  // here) is itself above a fifth of the least-squares error, see
  // bench/pivot_accuracy.
  const MonteCarlo plain = RunTrials(1001, 100, 0.1, 0.2, {}, {});
  const MonteCarlo robust =
      RunTrials(1001, 100, 0.1, 0.2, {LossType::kCauchy, 1.0, 1.0},
                {LossType::kCauchy, 0.5, 1.0});
  std::printf(
      "20%% slipped, sigma 0.1 mm: post RMSE least squares %.3f, "
      "pose+cauchy(1 mm) %.3f, markers+cauchy(0.5 mm) %.3f; exact rejections "
      "%d and %d of 100\n",
      plain.post_rmse[kAlgebraic], robust.post_rmse[kPose],
      robust.post_rmse[kMarkers], robust.exact_rejections[kPose],
      robust.exact_rejections[kMarkers]);
  EXPECT_LT(robust.post_rmse[kPose], plain.post_rmse[kAlgebraic] / 5.0);
  EXPECT_LT(robust.post_rmse[kMarkers], plain.post_rmse[kAlgebraic] / 5.0);
  EXPECT_GE(robust.exact_rejections[kPose], 95);
  EXPECT_GE(robust.exact_rejections[kMarkers], 95);
  EXPECT_EQ(plain.exact_rejections[kPose], 0);  // least squares rejects none
}

TEST(PivotMethodRegistry, FindsMethodsByIdAndChecksTheOptionsFirst) {
  EXPECT_STREQ(FindPivotMethod("algebraic").id, "algebraic");
  EXPECT_STREQ(FindPivotMethod("markers").id, "markers");
  EXPECT_THAT([] { FindPivotMethod("joint"); },
              testing::ThrowsMessage<InputError>(
                  HasSubstr("valid methods: algebraic, averaged, sphere, "
                            "pose, markers")));
  // Ids are unique, and every method says what it needs.
  std::set<std::string> ids;
  for (const PivotMethodInfo& method : PivotMethods()) {
    EXPECT_TRUE(ids.insert(method.id).second) << method.id;
    EXPECT_NE(method.run, nullptr) << method.id;
    EXPECT_GT(std::string(method.description).size(), 10u) << method.id;
  }
  PivotCalibrationOptions bad;
  bad.refine.loss = {LossType::kHuber, -1.0, 1.0};
  EXPECT_THAT([&] { EstimatePivot(FindPivotMethod("pose"), {}, bad); },
              testing::ThrowsMessage<InputError>(HasSubstr("huber loss")));
  bad = {};
  bad.pivot.min_rotation_deg = -5.0;
  EXPECT_THAT([&] { EstimatePivot(FindPivotMethod("algebraic"), {}, bad); },
              testing::ThrowsMessage<InputError>(
                  HasSubstr("between 0 and 180 degrees, got -5")));
  const SyntheticPivot rec = Record(8, 0.2);
  const PivotEstimate algebraic =
      EstimatePivot(FindPivotMethod("algebraic"), rec.frames);
  EXPECT_EQ(algebraic.poses.size(), rec.frames.size());
  EXPECT_EQ(algebraic.geometry.size(), 6);
  EXPECT_TRUE(algebraic.post.valid);
  EXPECT_EQ(algebraic.solver.iterations, 0);
}

// speed: the pose term's closed-form Jacobian is automatic
// differentiation's, with and without a tool-frame metric.
TEST(PivotErrorTerms, PoseJacobianInClosedFormIsAutodiffs) {
  Rng rng(43);
  const double tip[3] = {3.0, -1.0, 160.0};
  const double post[3] = {-800.0, -80.0, -2100.0};
  const double* parameters[2] = {tip, post};
  Eigen::Matrix3d skewed;
  skewed << 3.0, 0.2, -0.1, 0.0, 0.5, 0.3, 0.0, 0.0, 0.7;
  for (const Eigen::Matrix3d& metric :
       {Eigen::Matrix3d::Identity().eval(), skewed}) {
    for (int trial = 0; trial < 20; ++trial) {
      const Rigid3 pose = RandomRigid(300.0, &rng);
      ceres::AutoDiffCostFunction<PivotPoseErrorTerm, 3, 3, 3> autodiff(
          new PivotPoseErrorTerm(pose, metric));
      std::unique_ptr<ceres::CostFunction> closed(
          PivotPoseErrorTerm::Create(pose, metric));
      Eigen::Matrix<double, 3, 3, Eigen::RowMajor> ja[2], jc[2];
      double* jacobians_a[2] = {ja[0].data(), ja[1].data()};
      double* jacobians_c[2] = {jc[0].data(), jc[1].data()};
      Vec3 ra, rc, r_only;
      ASSERT_TRUE(autodiff.Evaluate(parameters, ra.data(), jacobians_a));
      ASSERT_TRUE(closed->Evaluate(parameters, rc.data(), jacobians_c));
      ASSERT_TRUE(closed->Evaluate(parameters, r_only.data(), nullptr));
      EXPECT_LE((rc - ra).norm(), 1e-12 * ra.norm());
      EXPECT_LE((r_only - ra).norm(), 1e-12 * ra.norm());
      for (int b = 0; b < 2; ++b) {
        EXPECT_LE((jc[b] - ja[b]).norm(), 1e-12 * ja[b].norm()) << b;
      }
    }
  }
}

TEST(PivotErrorTerms, AutodiffJacobiansMatchNumeric) {
  Rng rng(41);
  const double post[3] = {200.0, 190.0, 210.0};
  {
    std::unique_ptr<ceres::CostFunction> cost(
        PivotPoseErrorTerm::Create(RandomRigid(200.0, &rng)));
    const double tip[3] = {1.0, -2.0, -150.0};
    EXPECT_TRUE(
        JacobiansMatchNumeric(*cost, {nullptr, nullptr}, {tip, post}, 1e-7));
  }
  {
    const PointCloud markers = RandomPoints(4, 50.0, &rng);
    std::unique_ptr<ceres::CostFunction> cost(
        PivotMarkerFrameErrorTerm::Create(markers));
    const Eigen::Quaterniond q(RandomRotation(&rng));
    const double rotation[4] = {q.w(), q.x(), q.y(), q.z()};
    const PointCloud relative = RandomPoints(4, 150.0, &rng);
    std::vector<const double*> parameters = {rotation};
    for (int j = 0; j < 4; ++j) {
      parameters.push_back(relative.points().col(j).data());
    }
    parameters.push_back(post);
    ceres::QuaternionManifold quaternion_manifold;
    std::vector<const ceres::Manifold*> manifolds(6, nullptr);
    manifolds[0] = &quaternion_manifold;
    EXPECT_TRUE(JacobiansMatchNumeric(*cost, manifolds, parameters, 1e-7));
  }
}

}  // namespace
}  // namespace ciscal
