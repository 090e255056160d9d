#include "ciscal/solvers/optim/schur_covariance.h"

#include <ceres/cost_function.h>
#include <glog/logging.h>

#include <Eigen/Eigenvalues>
#include <map>
#include <unordered_set>

namespace ciscal {
namespace {

// ceres::Covariance's default min_reciprocal_condition_number.
constexpr double kMinReciprocalCondition = 1e-14;

// The inverse of a symmetric positive definite matrix, or false when its
// reciprocal condition number is below kMinReciprocalCondition.
bool InverseIfRegular(const Eigen::MatrixXd& matrix, Eigen::MatrixXd* inverse) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(matrix);
  if (eigen.info() != Eigen::Success) return false;
  const Eigen::VectorXd& values = eigen.eigenvalues();  // ascending
  if (!(values.size() > 0 && values(0) > 0.0 &&
        values(0) >= kMinReciprocalCondition * values(values.size() - 1))) {
    return false;
  }
  *inverse = eigen.eigenvectors() * values.cwiseInverse().asDiagonal() *
             eigen.eigenvectors().transpose();
  return true;
}

using RowMajor =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

}  // namespace

bool SchurMarginalCovariance(ceres::Problem* problem,
                             const std::vector<const double*>& shared,
                             Eigen::MatrixXd* covariance) {
  std::map<const double*, int> offset;  // column of each shared block
  int size = 0;
  for (const double* block : shared) {
    CHECK(!problem->IsParameterBlockConstant(block))
        << "a shared block must be variable";
    CHECK_EQ(problem->ParameterBlockTangentSize(block),
             problem->ParameterBlockSize(block))
        << "shared blocks must be Euclidean";
    offset[block] = size;
    size += problem->ParameterBlockSize(block);
  }
  Eigen::MatrixXd v = Eigen::MatrixXd::Zero(size, size);           // sum B^T B
  Eigen::MatrixXd eliminated = Eigen::MatrixXd::Zero(size, size);  // W^T U^-1 W
  std::unordered_set<const double*> frame_blocks_seen;

  std::vector<ceres::ResidualBlockId> residual_blocks;
  problem->GetResidualBlocks(&residual_blocks);
  std::vector<double*> blocks;
  std::vector<RowMajor> jacobians;
  std::vector<double*> jacobian_pointers;
  Eigen::VectorXd residuals;
  Eigen::MatrixXd b, a, u_inverse;
  for (const ceres::ResidualBlockId id : residual_blocks) {
    problem->GetParameterBlocksForResidualBlock(id, &blocks);
    const int rows =
        problem->GetCostFunctionForResidualBlock(id)->num_residuals();
    jacobians.resize(blocks.size());
    jacobian_pointers.assign(blocks.size(), nullptr);
    int frame = -1;  // index in `blocks` of the frame block, if any
    for (size_t i = 0; i < blocks.size(); ++i) {
      if (problem->IsParameterBlockConstant(blocks[i])) continue;
      jacobians[i].resize(rows, problem->ParameterBlockTangentSize(blocks[i]));
      jacobian_pointers[i] = jacobians[i].data();
      if (offset.count(blocks[i]) == 0) {
        CHECK_EQ(frame, -1) << "a residual block touches two frame blocks";
        CHECK(frame_blocks_seen.insert(blocks[i]).second)
            << "a frame block is shared by two residual blocks";
        frame = static_cast<int>(i);
      }
    }
    residuals.resize(rows);
    double cost = 0.0;
    if (!problem->EvaluateResidualBlock(id, /*apply_loss_function=*/true, &cost,
                                        residuals.data(),
                                        jacobian_pointers.data())) {
      return false;
    }
    b.setZero(rows, size);
    for (size_t i = 0; i < blocks.size(); ++i) {
      const auto shared_block = offset.find(blocks[i]);
      if (jacobian_pointers[i] == nullptr || shared_block == offset.end()) {
        continue;
      }
      b.middleCols(shared_block->second, jacobians[i].cols()) = jacobians[i];
    }
    v.noalias() += b.transpose() * b;
    if (frame >= 0) {
      a = jacobians[frame];
      const Eigen::MatrixXd w = a.transpose() * b;
      if (!InverseIfRegular(a.transpose() * a, &u_inverse)) return false;
      eliminated.noalias() += w.transpose() * u_inverse * w;
    }
  }
  Eigen::MatrixXd schur = v - eliminated;
  schur = 0.5 * (schur + schur.transpose());
  Eigen::MatrixXd inverse;
  if (!InverseIfRegular(schur, &inverse) || !inverse.allFinite()) return false;
  *covariance = inverse;
  return true;
}

}  // namespace ciscal
