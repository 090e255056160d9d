#include "ciscal/solvers/uncertainty/tool_frame.h"

#include "ciscal/core/error.h"
#include "ciscal/solvers/registration/registration.h"
#include "ciscal/solvers/uncertainty/pivot_sandwich_internal.h"

namespace ciscal {

PointCloud MarkersInToolFrame(const std::vector<Rigid3>& poses,
                              const std::vector<PointCloud>& markers) {
  if (poses.empty() || poses.size() != markers.size()) {
    throw InputError("tool frame: expected one marker frame per pose, got " +
                     std::to_string(markers.size()) + " for " +
                     std::to_string(poses.size()) + " poses");
  }
  Eigen::Matrix3Xd sum = Eigen::Matrix3Xd::Zero(3, markers[0].size());
  for (size_t k = 0; k < poses.size(); ++k) {
    if (markers[k].size() != markers[0].size()) {
      throw InputError("tool frame: frame " + std::to_string(k) + " has " +
                       std::to_string(markers[k].size()) +
                       " markers, frame 0 " +
                       std::to_string(markers[0].size()));
    }
    sum += poses[k].inverse() * markers[k].points();
  }
  return PointCloud(sum / static_cast<double>(poses.size()));
}

Rigid3 ModelToToolFrame(const PointCloud& geometry,
                        const PointCloud& tool_markers) {
  return Register(RegistrationMethod::kHorn, geometry, tool_markers);
}

void MoveTipToToolFrame(const std::vector<Rigid3>& poses,
                        const std::vector<PointCloud>& markers,
                        PivotEstimate* estimate) {
  const Rigid3 to_tool =
      ModelToToolFrame(estimate->geometry, MarkersInToolFrame(poses, markers));
  estimate->pivot.tip = to_tool * estimate->pivot.tip;
  if (estimate->tip.valid) {
    const Eigen::Matrix3d r = to_tool.linear();
    estimate->tip =
        MakePointUncertainty(r * estimate->tip.covariance * r.transpose());
  }
}

// With a_j = R (h_j - hbar), the registration turns by w = -A^-1 sum_j
// a_j x (R (dh_j - dhbar)), A = sum_j (|a_j|^2 I - a_j a_j^T), and tip_tool
// moves by (R hbar) x w - R dhbar.
Eigen::MatrixXd TipInToolFrameJacobian(const PointCloud& geometry,
                                       const Vec3& tip,
                                       const Eigen::Matrix3d& r) {
  const int n = geometry.size();
  const Vec3 hbar = geometry.points().rowwise().mean() - tip;
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  std::vector<Vec3> arms(n);
  for (int j = 0; j < n; ++j) {
    arms[j] = r * (geometry.point(j) - tip - hbar);
    a += arms[j].squaredNorm() * Eigen::Matrix3d::Identity() -
         arms[j] * arms[j].transpose();
  }
  const Eigen::Matrix3d a_inverse = a.inverse();
  const Eigen::Matrix3d lever = Skew(r * hbar);  // (R hbar) x
  Eigen::MatrixXd jacobian(3, 3 * n);
  for (int j = 0; j < n; ++j) {
    // d w / d dh_j: the a_j x (R dh_j) term less the centroid's share.
    Eigen::Matrix3d dw = Eigen::Matrix3d::Zero();
    for (int i = 0; i < n; ++i) {
      dw -= a_inverse * Skew(arms[i]) * r * ((i == j) - 1.0 / n);
    }
    jacobian.middleCols<3>(3 * j) = lever * dw - r / n;
  }
  return jacobian;
}

}  // namespace ciscal
