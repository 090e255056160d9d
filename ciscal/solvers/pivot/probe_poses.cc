#include "ciscal/solvers/pivot/probe_poses.h"

#include "ciscal/core/error.h"

namespace ciscal {

ProbePoses EstimateProbePoses(const std::vector<PointCloud>& frames,
                              RegistrationMethod method) {
  if (frames.empty()) throw InputError("no probe frames to calibrate from");
  ProbePoses result;
  result.geometry = frames[0].Centered();
  result.poses.reserve(frames.size());
  for (size_t k = 0; k < frames.size(); ++k) {
    result.poses.push_back(WithContext(
        "frame " + std::to_string(k + 1) + " (frame 1's markers onto it)",
        [&] { return Register(method, result.geometry, frames[k]); }));
  }
  return result;
}

}  // namespace ciscal
