#include "ciscal/solvers/pivot/marker_conditioning.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>

#include "ciscal/core/error.h"

namespace ciscal {

MarkerConditioning MeasureMarkerConditioning(
    const std::vector<PointCloud>& frames, const ProbePoses& probe) {
  MarkerConditioning conditioning;
  const int n = probe.geometry.size();
  conditioning.num_markers = n;
  const Eigen::Matrix3Xd centred = probe.geometry.Centered().points();
  const Eigen::Matrix3d m = centred * centred.transpose();
  const Eigen::Vector3d eigenvalues =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m).eigenvalues();
  conditioning.weakest_spread_mm =
      std::sqrt(std::max(0.0, eigenvalues[0] + eigenvalues[1]));
  double squares = 0.0;
  for (size_t k = 0; k < frames.size() && k < probe.poses.size(); ++k) {
    squares += (probe.geometry.Transformed(probe.poses[k]).points() -
                frames[k].points())
                   .squaredNorm();
  }
  const long long dof =
      static_cast<long long>(probe.poses.size()) * std::max(0, 3 * n - 6);
  conditioning.noise_sigma_mm = dof > 0 ? std::sqrt(squares / dof) : 0.0;
  if (conditioning.noise_sigma_mm > 0.0) {
    conditioning.rotation_sigma_deg = conditioning.weakest_spread_mm > 0.0
                                          ? conditioning.noise_sigma_mm /
                                                conditioning.weakest_spread_mm *
                                                180.0 / M_PI
                                          : HUGE_VAL;
  }
  return conditioning;
}

void CheckPoseMethodConditioning(const MarkerConditioning& conditioning) {
  if (!(conditioning.rotation_sigma_deg > kMaxPoseRotationSigmaDeg)) return;
  char message[1024];
  std::snprintf(
      message, sizeof(message),
      "the probe's %d markers are nearly collinear for their noise: they "
      "spread %.3g mm across their longest axis against %.3g mm of marker "
      "noise (from the frames' registration residuals), so each frame's pose "
      "turns by about %.3g degrees at random about that axis (at most %.1f "
      "allowed); a per-frame pose fit followed by the pivot would be biased "
      "far beyond its reported uncertainty; use the joint marker model "
      "(--method=ceres --model=markers), which fixes each rotation by the "
      "pivot, or a probe with markers off one line",
      conditioning.num_markers, conditioning.weakest_spread_mm,
      conditioning.noise_sigma_mm, conditioning.rotation_sigma_deg,
      kMaxPoseRotationSigmaDeg);
  throw InputError(message);
}

}  // namespace ciscal
