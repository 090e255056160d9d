#include "ciscal/solvers/optim/ceres_solve.h"

#include <ceres/covariance.h>
#include <ceres/solver.h>

#include <Eigen/Geometry>
#include <memory>

namespace ciscal {

SolverStats SolveProblem(const RefineOptions& options, ceres::Problem* problem,
                         ceres::LinearSolverType linear_solver) {
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = linear_solver;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = 1e-14;
  solver_options.gradient_tolerance = 1e-14;
  solver_options.parameter_tolerance = 1e-14;
  solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, problem, &summary);
  SolverStats stats;
  stats.initial_cost = summary.initial_cost;
  stats.final_cost = summary.final_cost;
  stats.iterations =
      summary.num_successful_steps + summary.num_unsuccessful_steps;
  stats.usable = summary.IsSolutionUsable();
  stats.report = summary.BriefReport();
  return stats;
}

bool ParameterCovariance(const std::vector<const double*>& blocks,
                         ceres::Problem* problem, Eigen::MatrixXd* covariance) {
  // Sparse QR first (3x faster on the 1151-frame recording's pose model);
  // it fails on a rank-deficient Jacobian, and dense SVD then decides.
  ceres::Covariance::Options covariance_options;
  covariance_options.algorithm_type = ceres::SPARSE_QR;
  covariance_options.num_threads = 1;
  auto estimator = std::make_unique<ceres::Covariance>(covariance_options);
  if (!estimator->Compute(blocks, problem)) {
    covariance_options.algorithm_type = ceres::DENSE_SVD;
    estimator = std::make_unique<ceres::Covariance>(covariance_options);
    if (!estimator->Compute(blocks, problem)) return false;
  }
  int size = 0;
  for (const double* block : blocks) size += problem->ParameterBlockSize(block);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>
      row_major(size, size);
  if (!estimator->GetCovarianceMatrix(blocks, row_major.data())) return false;
  // A zero Jacobian (every block rejected) passes the rank test as 0/0.
  if (!row_major.allFinite()) return false;
  *covariance = row_major;
  return true;
}

CeresQuaternion ToCeresQuaternion(const Eigen::Matrix3d& rotation) {
  const Eigen::Quaterniond q(rotation);
  return {q.w(), q.x(), q.y(), q.z()};
}

Eigen::Matrix3d FromCeresQuaternion(const CeresQuaternion& q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3])
      .normalized()
      .toRotationMatrix();
}

}  // namespace ciscal
