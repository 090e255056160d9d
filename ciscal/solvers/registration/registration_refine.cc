#include "ciscal/solvers/registration/registration_refine.h"

#include <ceres/manifold.h>
#include <ceres/problem.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>

#include "ciscal/core/error.h"
#include "ciscal/solvers/optim/ceres_solve.h"
#include "ciscal/solvers/registration/registration_error_term.h"
#include "ciscal/solvers/registration/registration_input.h"

namespace ciscal {
namespace {

// The square-root information S_i of every point (|S_i e|^2 = e^T W_i e).
std::vector<Eigen::Matrix3d> SqrtInformation(const PointNoise& noise,
                                             int num_points) {
  const auto size_error = [num_points](const char* what, size_t size) {
    return InputError(std::string("registration refinement: ") + what +
                      " for " + std::to_string(size) +
                      " points, but there are " + std::to_string(num_points));
  };
  if (!noise.weights.empty() && !noise.covariances.empty()) {
    throw InputError(
        "registration refinement: give per-point weights or per-point "
        "covariances, not both");
  }
  std::vector<Eigen::Matrix3d> roots(num_points, Eigen::Matrix3d::Identity());
  if (!noise.weights.empty()) {
    if (static_cast<int>(noise.weights.size()) != num_points) {
      throw size_error("weights", noise.weights.size());
    }
    for (int i = 0; i < num_points; ++i) {
      const double w = noise.weights[i];
      if (!(std::isfinite(w) && w > 0.0)) {
        throw InputError("registration refinement: weight of point " +
                         std::to_string(i) + " is " + std::to_string(w) +
                         ", weights must be positive");
      }
      roots[i] *= std::sqrt(w);
    }
  }
  if (!noise.covariances.empty()) {
    if (static_cast<int>(noise.covariances.size()) != num_points) {
      throw size_error("covariances", noise.covariances.size());
    }
    for (int i = 0; i < num_points; ++i) {
      const Eigen::Matrix3d& sigma = noise.covariances[i];
      const Eigen::LLT<Eigen::Matrix3d> llt(sigma);
      if (!sigma.allFinite() || !sigma.isApprox(sigma.transpose()) ||
          llt.info() != Eigen::Success) {
        throw InputError("registration refinement: covariance of point " +
                         std::to_string(i) +
                         " is not symmetric positive definite");
      }
      // W = Sigma^-1 = L L^T, S = L^T.
      const Eigen::LLT<Eigen::Matrix3d> information(
          llt.solve(Eigen::Matrix3d::Identity()));
      roots[i] = information.matrixL().transpose();
    }
  }
  return roots;
}

}  // namespace

RegistrationRefinement RefineRegistration(const PointCloud& from,
                                          const PointCloud& to,
                                          const Rigid3& initial,
                                          const RefineOptions& options,
                                          const PointNoise& noise) {
  options.Validate();
  CheckRegistrationInput(from, to);
  const std::vector<Eigen::Matrix3d> roots =
      SqrtInformation(noise, from.size());
  std::unique_ptr<ceres::LossFunction> loss = MakeLoss(options.loss);
  const ceres::LossFunction* loss_view = loss.get();

  CeresQuaternion rotation = ToCeresQuaternion(initial.linear());
  Vec3 translation = initial.translation();
  ceres::Problem problem;
  ceres::LossFunction* shared_loss = loss.release();  // owned by `problem`
  for (int i = 0; i < from.size(); ++i) {
    problem.AddResidualBlock(
        RegistrationErrorTerm::Create(from.point(i), to.point(i), roots[i]),
        shared_loss, rotation.data(), translation.data());
  }
  problem.SetManifold(rotation.data(), new ceres::QuaternionManifold);

  RegistrationRefinement result;
  result.solver = SolveProblem(options, &problem);
  result.transform = MakeRigid(FromCeresQuaternion(rotation), translation);
  double sum_squares = 0.0;
  for (int i = 0; i < from.size(); ++i) {
    const Vec3 error = result.transform * from.point(i) - to.point(i);
    result.residuals_mm.push_back(error.norm());
    sum_squares += error.squaredNorm();
    if (RobustWeight(loss_view, (roots[i] * error).squaredNorm()) <
        kRejectedWeight) {
      result.rejected_points.push_back(i);
    }
  }
  result.rms_mm = std::sqrt(sum_squares / from.size());
  return result;
}

}  // namespace ciscal
