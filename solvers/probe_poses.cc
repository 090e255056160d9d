#include "solvers/probe_poses.h"

#include "core/error.h"

namespace ciscal {

ProbePoses EstimateProbePoses(const std::vector<PointCloud>& frames,
                              RegistrationMethod method) {
  if (frames.empty()) throw InputError("no probe frames to calibrate from");
  ProbePoses result;
  result.geometry = frames[0].Centered();
  result.poses.reserve(frames.size());
  for (const PointCloud& frame : frames) {
    result.poses.push_back(Register(method, result.geometry, frame));
  }
  return result;
}

}  // namespace ciscal
