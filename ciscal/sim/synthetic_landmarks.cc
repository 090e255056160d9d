#include "ciscal/sim/synthetic_landmarks.h"

#include <glog/logging.h>

#include <cmath>

#include "ciscal/sim/synthetic.h"

namespace ciscal {
namespace {

Vec3 Gaussian(const Vec3& sigma, Rng* rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Vec3 v;
  for (int k = 0; k < 3; ++k) v[k] = sigma[k] * normal(*rng);
  return v;
}

// A point on the upper half of the ellipsoid, uniform in direction.
Vec3 OnUpperEllipsoid(const Vec3& semi_axes, Rng* rng) {
  Vec3 d = Gaussian(Vec3::Ones(), rng).normalized();
  d.z() = std::fabs(d.z());
  return semi_axes.cwiseProduct(d);
}

}  // namespace

LandmarkProblem GenerateLandmarkProblem(const LandmarkScenario& scenario,
                                        Rng* rng) {
  CHECK_GE(scenario.num_landmarks, 3);
  LandmarkProblem problem;
  Eigen::Matrix3Xd model(3, scenario.num_landmarks);
  for (int i = 0; i < scenario.num_landmarks; ++i) {
    model.col(i) = OnUpperEllipsoid(scenario.semi_axes_mm, rng);
    problem.labels.push_back("F-" + std::to_string(i + 1));
  }
  problem.model_true = PointCloud(model);
  problem.moving_to_fixed = RandomRigid(scenario.translation_range_mm, rng);
  Eigen::Matrix3Xd targets(3, scenario.num_targets);
  for (int t = 0; t < scenario.num_targets; ++t) {
    targets.col(t) = OnUpperEllipsoid(0.5 * scenario.semi_axes_mm, rng);
    problem.target_labels.push_back("T-" + std::to_string(t + 1));
  }
  problem.targets = PointCloud(targets);
  const Eigen::Matrix3d model_covariance =
      scenario.model_sigma_mm.cwiseAbs2().asDiagonal();
  const double d2 = scenario.digitizer_sigma_mm * scenario.digitizer_sigma_mm;
  problem.covariances.assign(
      scenario.num_landmarks,
      model_covariance + d2 * Eigen::Matrix3d::Identity());
  DrawLandmarkNoise(scenario, &problem, rng);
  return problem;
}

void DrawLandmarkNoise(const LandmarkScenario& scenario,
                       LandmarkProblem* problem, Rng* rng) {
  const Rigid3 fixed_to_moving = problem->moving_to_fixed.inverse();
  const int n = problem->model_true.size();
  Eigen::Matrix3Xd fixed(3, n), moving(3, n);
  for (int i = 0; i < n; ++i) {
    const Vec3 truth = problem->model_true.point(i);
    fixed.col(i) = truth + Gaussian(scenario.model_sigma_mm, rng);
    Vec3 touched = fixed_to_moving * truth +
                   Gaussian(Vec3::Constant(scenario.digitizer_sigma_mm), rng);
    if (i == scenario.slip_landmark) {
      touched += scenario.slip_mm * Gaussian(Vec3::Ones(), rng).normalized();
    }
    moving.col(i) = touched;
  }
  problem->fixed = PointCloud(fixed);
  problem->moving = PointCloud(moving);
}

}  // namespace ciscal
