#ifndef CISCAL_SOLVERS_PIVOT_SANDWICH_INTERNAL_H_
#define CISCAL_SOLVERS_PIVOT_SANDWICH_INTERNAL_H_

#include <ceres/loss_function.h>

#include <Eigen/Core>
#include <functional>

#include "ciscal/core/point_cloud.h"

namespace ciscal {

// The cross-product matrix: Skew(v) w = v x w.
inline Eigen::Matrix3d Skew(const Vec3& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// Frame k's part of a sandwich covariance (pivot_correlated_covariance.h):
// its information in the IRLS form (rho'' left out) and exact, and its
// score.
struct FrameTerms {
  Eigen::MatrixXd irls, exact;
  Eigen::VectorXd score;
};
using FrameTermsFn = std::function<void(int k, FrameTerms* terms)>;

// The joint marker model's terms of one frame in theta = (h_1..h_n, post)
// at the solution (its rotation, the geometry, tip and post): e_j = G_j -
// R (g_j - tip) - post, `loss` on sum_j |e_j|^2 (nullptr: least squares).
// The frame's rotation is profiled out of the information unless it is the
// gauge; the score needs no correction for it (stationary in the rotation
// at the solution).
void MarkerModelFrameTerms(const PointCloud& markers,
                           const Eigen::Matrix3d& rotation,
                           const PointCloud& geometry, const Vec3& tip,
                           const Vec3& post, const ceres::LossFunction* loss,
                           bool profile_rotation, FrameTerms* terms);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_PIVOT_SANDWICH_INTERNAL_H_
