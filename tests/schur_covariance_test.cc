#include "ciscal/solvers/optim/schur_covariance.h"

#include <ceres/manifold.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>

#include "ciscal/sim/synthetic.h"
#include "ciscal/solvers/optim/ceres_solve.h"
#include "ciscal/solvers/optim/robust_loss.h"
#include "ciscal/solvers/pivot/pivot_error_terms.h"
#include "ciscal/solvers/registration/registration.h"

namespace ciscal {
namespace {

// The joint marker model's problem as ciscal/solvers/estimators/pivot_joint.cc
// builds it (rotations per frame, h_j, post; R_0 held at the identity), solved.
struct JointProblem {
  ceres::Problem problem;
  std::vector<std::array<double, 4>> rotations;
  std::vector<Vec3> relative;
  Vec3 post;

  JointProblem(const SyntheticPivot& rec, LossType loss_type,
               const std::vector<int>& held_frames) {
    const int n = rec.geometry.size();
    const Eigen::Matrix3d q0 = rec.poses[0].linear();
    for (const Rigid3& pose : rec.poses) {
      const Eigen::Quaterniond q(pose.linear() * q0.transpose());
      rotations.push_back({q.w(), q.x(), q.y(), q.z()});
    }
    rotations[0] = {1, 0, 0, 0};
    for (int j = 0; j < n; ++j) {
      relative.push_back(q0 * (rec.geometry.point(j) - rec.tip));
    }
    post = rec.post;
    LossOptions loss;
    loss.type = loss_type;
    loss.scale_mm = 0.3;
    ceres::LossFunction* shared_loss =
        MakeLoss(ScaledLossOptions(loss, std::sqrt(n))).release();
    for (size_t k = 0; k < rec.frames.size(); ++k) {
      std::vector<double*> blocks = {rotations[k].data()};
      for (Vec3& h : relative) blocks.push_back(h.data());
      blocks.push_back(post.data());
      problem.AddResidualBlock(PivotMarkerFrameErrorTerm::Create(rec.frames[k]),
                               shared_loss, blocks);
      problem.SetManifold(rotations[k].data(), new ceres::QuaternionManifold);
    }
    problem.SetParameterBlockConstant(rotations[0].data());
    SolveProblem(RefineOptions(), &problem, ceres::DENSE_SCHUR);
    for (int k : held_frames) {
      problem.SetParameterBlockConstant(rotations[k].data());
    }
  }

  std::vector<const double*> Shared() const {
    std::vector<const double*> blocks;
    for (const Vec3& h : relative) blocks.push_back(h.data());
    blocks.push_back(post.data());
    return blocks;
  }
};

SyntheticPivot Recording(int markers, int frames, double sigma, double slip,
                         uint64_t seed) {
  Rng rng(seed);
  PivotScenario scenario;
  scenario.num_markers = markers;
  scenario.num_frames = frames;
  scenario.noise_sigma_mm = sigma;
  scenario.outlier_fraction = slip;
  return GeneratePivotRecording(scenario, &rng);
}

void ExpectSameAsCeres(JointProblem* joint, const std::string& what) {
  Eigen::MatrixXd ceres_covariance, schur;
  ASSERT_TRUE(
      ParameterCovariance(joint->Shared(), &joint->problem, &ceres_covariance))
      << what;
  ASSERT_TRUE(SchurMarginalCovariance(&joint->problem, joint->Shared(), &schur))
      << what;
  ASSERT_EQ(schur.rows(), ceres_covariance.rows());
  const double relative =
      (schur - ceres_covariance).norm() / ceres_covariance.norm();
  EXPECT_LT(relative, 1e-9) << what;
  // The post's own block too, which is what the reports print.
  const Eigen::Matrix3d post_ceres = ceres_covariance.bottomRightCorner<3, 3>();
  EXPECT_LT(
      (schur.bottomRightCorner<3, 3>() - post_ceres).norm() / post_ceres.norm(),
      1e-9)
      << what;
}

TEST(SchurCovariance, EqualsCeresDenseSvdOnTheJointPivotModel) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    for (int markers : {3, 4, 6}) {
      JointProblem joint(Recording(markers, 10, 0.2, 0.0, seed),
                         LossType::kTrivial, {});
      ExpectSameAsCeres(&joint, "least squares, seed " + std::to_string(seed) +
                                    ", " + std::to_string(markers) +
                                    " markers");
    }
  }
}

TEST(SchurCovariance, EqualsCeresWithARobustLossAndHeldFrames) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const SyntheticPivot rec = Recording(5, 15, 0.1, 0.2, seed);
    // As RefinePivotJoint does: the slipped frames' rotations held fixed.
    JointProblem joint(rec, LossType::kCauchy, rec.outlier_frames);
    ExpectSameAsCeres(&joint, "cauchy, seed " + std::to_string(seed));
  }
}

// The pose model (tip and post only, no frame blocks), as RefinePivotPoses
// builds it: the same as ceres::Covariance, least squares and robust.
TEST(SchurCovariance, EqualsCeresOnThePoseModel) {
  for (const LossType type : {LossType::kTrivial, LossType::kCauchy}) {
    const SyntheticPivot rec = Recording(4, 40, 0.2, 0.2, 7);
    Vec3 tip = rec.tip, post = rec.post;
    LossOptions loss;
    loss.type = type;
    loss.scale_mm = 1.0;
    ceres::Problem problem;
    ceres::LossFunction* shared_loss = MakeLoss(loss).release();
    for (const PointCloud& frame : rec.frames) {  // measured, slips included
      const Rigid3 pose =
          Register(RegistrationMethod::kHorn, rec.geometry, frame);
      problem.AddResidualBlock(PivotPoseErrorTerm::Create(pose), shared_loss,
                               tip.data(), post.data());
    }
    SolveProblem(RefineOptions(), &problem);
    Eigen::MatrixXd ceres_covariance, schur;
    ASSERT_TRUE(ParameterCovariance({tip.data(), post.data()}, &problem,
                                    &ceres_covariance));
    ASSERT_TRUE(
        SchurMarginalCovariance(&problem, {tip.data(), post.data()}, &schur));
    EXPECT_LT((schur - ceres_covariance).norm() / ceres_covariance.norm(), 1e-9)
        << LossTypeToString(type);
  }
}

TEST(SchurCovariance, RefusesAnUnobservableDirectionAsCeresDoes) {
  JointProblem joint(Recording(4, 8, 0.1, 0.0, 3), LossType::kTrivial, {});
  // Freeing R_0 frees the gauge: the probe frame's orientation.
  joint.problem.SetParameterBlockVariable(joint.rotations[0].data());
  Eigen::MatrixXd ceres_covariance, schur;
  EXPECT_FALSE(
      ParameterCovariance(joint.Shared(), &joint.problem, &ceres_covariance));
  EXPECT_FALSE(SchurMarginalCovariance(&joint.problem, joint.Shared(), &schur));
}

}  // namespace
}  // namespace ciscal
