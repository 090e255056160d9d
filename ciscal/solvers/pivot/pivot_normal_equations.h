#ifndef CISCAL_SOLVERS_PIVOT_NORMAL_EQUATIONS_H_
#define CISCAL_SOLVERS_PIVOT_NORMAL_EQUATIONS_H_

#include <Eigen/Core>

#include "ciscal/core/point_cloud.h"

namespace ciscal {

// The weighted algebraic pivot problem
//   min_{tip, post} sum_k w_k |R_k tip + p_k - post|^2
// (the system [R_k  -I] [tip; post] = -p_k of SolvePivotAlgebraic, rows of
// frame k weighted by w_k) in O(1) memory and O(K) time. For a given tip the
// best post is the weighted mean of F_k tip, post = Rbar tip + pbar, so the
// tip solves the 3x3 normal equations
//   (I - Rbar^T Rbar) tip = Rbar^T pbar - mean_w(R_k^T p_k),
// with Rbar, pbar and mean_w the w-weighted means. Same optimum as the SVD of
// the stacked 3K x 6 system. Translations are accumulated relative to the
// first frame's, which keeps the cancellation in the right-hand side small
// for a tracker 2 m away.
class PivotNormalEquations {
 public:
  void Add(const Rigid3& pose, double weight = 1.0);
  double weight() const { return weight_; }

  // I - Rbar^T Rbar, whose eigenvalues say how well the tip is determined:
  // for two frames theta apart they are 0 (along the rotation axis) and
  // sin^2(theta / 2) twice.
  Eigen::Matrix3d Curvature() const;

  // The weighted least-squares tip and post; false (leaving them untouched)
  // when the smallest eigenvalue of Curvature() is below `min_eigenvalue`
  // (the rotations do not determine the tip) or no weight was added.
  bool Solve(Vec3* tip, Vec3* post, double min_eigenvalue = 1e-12) const;

 private:
  bool has_origin_ = false;
  Vec3 origin_ = Vec3::Zero();
  double weight_ = 0.0;
  Eigen::Matrix3d sum_rotation_ = Eigen::Matrix3d::Zero();
  Vec3 sum_translation_ = Vec3::Zero();
  Vec3 sum_rotated_translation_ = Vec3::Zero();  // sum_k w_k R_k^T p_k
};

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_PIVOT_NORMAL_EQUATIONS_H_
