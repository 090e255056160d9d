#include "ciscal/solvers/tool_frame.h"

#include "ciscal/core/error.h"
#include "ciscal/solvers/registration.h"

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

}  // namespace ciscal
