#include "ciscal/solvers/pivot/probe_geometry_average.h"

#include "ciscal/core/error.h"

namespace ciscal {

AveragedProbePoses EstimateProbePosesAveraged(
    const std::vector<PointCloud>& frames, RegistrationMethod method,
    const GeometryAverageOptions& options) {
  AveragedProbePoses result;
  result.probe = EstimateProbePoses(frames, method);
  ProbePoses& probe = result.probe;
  for (int i = 0; i < options.max_iterations; ++i) {
    Eigen::Matrix3Xd sum = Eigen::Matrix3Xd::Zero(3, probe.geometry.size());
    for (size_t k = 0; k < frames.size(); ++k) {
      sum += frames[k].Transformed(probe.poses[k].inverse()).points();
    }
    const PointCloud averaged =
        PointCloud(sum / static_cast<double>(frames.size())).Centered();
    result.last_change_mm =
        ComparePoints(averaged.points(), probe.geometry.points()).max;
    probe.geometry = averaged;
    for (size_t k = 0; k < frames.size(); ++k) {
      probe.poses[k] = Register(method, probe.geometry, frames[k]);
    }
    result.iterations = i + 1;
    if (result.last_change_mm <= options.tolerance_mm) break;
  }
  return result;
}

}  // namespace ciscal
