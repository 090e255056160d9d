#ifndef CISCAL_SOLVERS_PIVOT_ERROR_TERMS_H_
#define CISCAL_SOLVERS_PIVOT_ERROR_TERMS_H_

#include <ceres/autodiff_cost_function.h>
#include <ceres/dynamic_autodiff_cost_function.h>
#include <ceres/rotation.h>
#include <ceres/sized_cost_function.h>

#include "ciscal/core/point_cloud.h"

namespace ciscal {

// Pose-level pivot residual of one frame: r = R_k S R_k^T (F_k tip - post),
// with F_k the probe's (fixed) pose and S the tool-frame metric
// (ciscal/solvers/uncertainty/pivot_pose_metric.h): |r| = |S R_k^T (F_k tip -
// post)|, and the identity gives r = F_k tip - post exactly. Parameters: tip
// (3), post (3). Create() gives its cost with the Jacobian [W R_k, -W] (W = R_k
// S R_k^T) in closed form, summed in the order automatic differentiation of
// operator() sums it.
class PivotPoseErrorTerm {
 public:
  PivotPoseErrorTerm(const Rigid3& pose, const Eigen::Matrix3d& metric)
      : rotation_(pose.linear()),
        translation_(pose.translation()),
        whitening_(metric.isIdentity(0.0)
                       ? Eigen::Matrix3d::Identity()
                       : Eigen::Matrix3d(pose.linear() * metric *
                                         pose.linear().transpose())) {}

  template <typename T>
  bool operator()(const T* const tip, const T* const post, T* residual) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t(tip);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> p(post);
    Eigen::Map<Eigen::Matrix<T, 3, 1>> r(residual);
    r = whitening_.cast<T>() *
        (rotation_.cast<T>() * t + translation_.cast<T>() - p);
    return true;
  }

  static ceres::CostFunction* Create(
      const Rigid3& pose,
      const Eigen::Matrix3d& metric = Eigen::Matrix3d::Identity());

  class Cost;  // what Create() makes

 private:
  const Eigen::Matrix3d rotation_;
  const Vec3 translation_;
  const Eigen::Matrix3d whitening_;  // R S R^T
};

class PivotPoseErrorTerm::Cost : public ceres::SizedCostFunction<3, 3, 3> {
 public:
  explicit Cost(const PivotPoseErrorTerm& term) : term_(term) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* tip = parameters[0];
    const double* post = parameters[1];
    if (jacobians == nullptr) return term_(tip, post, residuals);
    // Three-term sums as Eigen's unrolled products sum them (a0 + (a1 +
    // a2)), so that value and Jacobian are automatic differentiation's.
    const auto sum3 = [](double a0, double a1, double a2) {
      return a0 + (a1 + a2);
    };
    const Eigen::Matrix3d& r = term_.rotation_;
    const Eigen::Matrix3d& w = term_.whitening_;
    double e[3];
    for (int i = 0; i < 3; ++i) {
      e[i] = sum3(r(i, 0) * tip[0], r(i, 1) * tip[1], r(i, 2) * tip[2]) +
             term_.translation_[i] - post[i];
    }
    for (int i = 0; i < 3; ++i) {
      residuals[i] = sum3(w(i, 0) * e[0], w(i, 1) * e[1], w(i, 2) * e[2]);
    }
    // Row-major 3 x 3 blocks: d r / d tip = W R, d r / d post = -W.
    if (jacobians[0] != nullptr) {
      for (int i = 0; i < 3; ++i) {
        for (int c = 0; c < 3; ++c) {
          jacobians[0][3 * i + c] =
              sum3(w(i, 0) * r(0, c), w(i, 1) * r(1, c), w(i, 2) * r(2, c));
        }
      }
    }
    if (jacobians[1] != nullptr) {
      for (int i = 0; i < 3; ++i) {
        for (int c = 0; c < 3; ++c) jacobians[1][3 * i + c] = -w(i, c);
      }
    }
    return true;
  }

 private:
  const PivotPoseErrorTerm term_;
};

inline ceres::CostFunction* PivotPoseErrorTerm::Create(
    const Rigid3& pose, const Eigen::Matrix3d& metric) {
  return new Cost(PivotPoseErrorTerm(pose, metric));
}

// Marker-level pivot residuals of one frame k (see pivot_joint.h): for every
// marker j,
//   r_j = G_kj - (R(q_k) h_j + post),   h_j = g_j - tip,
// stacked into 3n residuals so that a robust loss acts on the whole frame.
// Parameter blocks, in order: q_k [w, x, y, z] (4), h_0 .. h_{n-1} (3 each),
// post (3).
class PivotMarkerFrameErrorTerm {
 public:
  explicit PivotMarkerFrameErrorTerm(const PointCloud& markers)
      : markers_(markers) {}

  template <typename T>
  bool operator()(T const* const* parameters, T* residuals) const {
    const int n = markers_.size();
    const T* rotation = parameters[0];
    const T* post = parameters[n + 1];
    for (int j = 0; j < n; ++j) {
      T rotated[3];
      ceres::QuaternionRotatePoint(rotation, parameters[1 + j], rotated);
      for (int i = 0; i < 3; ++i) {
        residuals[3 * j + i] =
            T(markers_.points()(i, j)) - (rotated[i] + post[i]);
      }
    }
    return true;
  }

  static ceres::CostFunction* Create(const PointCloud& markers) {
    auto* cost =
        new ceres::DynamicAutoDiffCostFunction<PivotMarkerFrameErrorTerm,
                                               kStride>(
            new PivotMarkerFrameErrorTerm(markers));
    cost->AddParameterBlock(4);
    for (int j = 0; j < markers.size(); ++j) cost->AddParameterBlock(3);
    cost->AddParameterBlock(3);
    cost->SetNumResiduals(3 * markers.size());
    return cost;
  }

 private:
  // Derivatives evaluated per pass; the blocks are small.
  static constexpr int kStride = 10;
  const PointCloud markers_;
};

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_PIVOT_ERROR_TERMS_H_
