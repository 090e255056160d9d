#include "ciscal/solvers/uncertainty/pivot_crlb.h"

#include <glog/logging.h>

#include <Eigen/Eigenvalues>

namespace ciscal {
namespace {

// Eigenvalues of the Fisher information below this fraction of the largest
// belong to the gauge null space.
constexpr double kNullRatio = 1e-10;
constexpr int kGaugeDimension = 6;

Eigen::Matrix3d Skew(const Vec3& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

}  // namespace

Eigen::Matrix3d PivotPostCrlb(const std::vector<Rigid3>& poses,
                              const PointCloud& geometry, const Vec3& tip,
                              const Vec3& sigma_mm) {
  CHECK(!poses.empty());
  CHECK_GT(sigma_mm.minCoeff(), 0.0);
  const int num_frames = static_cast<int>(poses.size());
  const int num_markers = geometry.size();
  // Parameters: [rotation_k (3 each), g_j (3 each), tip, post].
  const int tip_index = 3 * (num_frames + num_markers);
  const int post_index = tip_index + 3;
  const int n = post_index + 3;
  const Eigen::Matrix3d whiten = sigma_mm.cwiseInverse().asDiagonal();

  Eigen::MatrixXd information = Eigen::MatrixXd::Zero(n, n);
  Eigen::Matrix<double, 3, Eigen::Dynamic> j(3, n);
  for (int k = 0; k < num_frames; ++k) {
    const Eigen::Matrix3d& r = poses[k].linear();
    for (int m = 0; m < num_markers; ++m) {
      // Derivatives of the model R_k exp([w]) (g_j - tip) + post at w = 0.
      j.setZero();
      j.block<3, 3>(0, 3 * k) = -r * Skew(geometry.point(m) - tip);
      j.block<3, 3>(0, 3 * (num_frames + m)) = r;
      j.block<3, 3>(0, tip_index) = -r;
      j.block<3, 3>(0, post_index) = Eigen::Matrix3d::Identity();
      const Eigen::Matrix<double, 3, Eigen::Dynamic> wj = whiten * j;
      information.noalias() += wj.transpose() * wj;
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(information);
  const Eigen::VectorXd& values = eigen.eigenvalues();
  const double threshold = kNullRatio * values[n - 1];
  int null_dimension = 0;
  Eigen::VectorXd inverse_values(n);
  for (int i = 0; i < n; ++i) {
    const bool null = values[i] <= threshold;
    null_dimension += null;
    inverse_values[i] = null ? 0.0 : 1.0 / values[i];
  }
  // More than the gauge missing means the post itself is unobservable.
  CHECK_EQ(null_dimension, kGaugeDimension)
      << "pivot recording without enough rotation for a bound";
  const Eigen::MatrixXd post_rows =
      eigen.eigenvectors().bottomRows<3>();  // 3 x n
  return post_rows * inverse_values.asDiagonal() * post_rows.transpose();
}

}  // namespace ciscal
