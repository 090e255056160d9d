#include "ciscal/solvers/spin/spin_axis_plus.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace ciscal {

PlusSpinAxis EstimateSpinAxisPlus(const std::vector<Rigid3>& recorded,
                                  const SpinOptions& options,
                                  double input_threshold_deg) {
  options.Validate();
  std::vector<Rigid3> poses;
  for (const Rigid3& pose : recorded) {
    if (poses.empty() ||
        Eigen::AngleAxisd(poses.back().linear().transpose() * pose.linear())
                    .angle() *
                180.0 / 3.14159265358979323846 >=
            input_threshold_deg) {
      poses.push_back(pose);
    }
  }
  CheckSpinFrames(poses, options);
  PlusSpinAxis result;
  result.frames_used = static_cast<int>(poses.size());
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
