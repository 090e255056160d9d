#include "ciscal/solvers/spin_axis_plus.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace ciscal {

PlusSpinAxis EstimateSpinAxisPlus(const std::vector<Rigid3>& poses,
                                  const SpinOptions& options) {
  options.Validate();
  CheckSpinFrames(poses, options);
  PlusSpinAxis result;
  for (size_t k = 1; k < poses.size(); ++k) {
    const Eigen::Matrix3d q_minus_i =
        (poses[k].inverse() * poses[k - 1]).linear() -
        Eigen::Matrix3d::Identity();
    result.a_matrix += q_minus_i.transpose() * q_minus_i;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(result.a_matrix);
  result.axis = eigen.eigenvectors().col(0).normalized();
  result.error =
      std::sqrt(std::max(0.0, eigen.eigenvalues()(0)) / poses.size());
  result.motion = MeasureSpinMotion(poses, result.axis);
  CheckSpinMotion(result.motion, options);
  return result;
}

}  // namespace ciscal
