#ifndef CISCAL_TESTS_MULTI_PIVOT_SUPPORT_H_
#define CISCAL_TESTS_MULTI_PIVOT_SUPPORT_H_

// What the multi-pivot tests of both models share.

#include <Eigen/Eigenvalues>
#include <vector>

#include "ciscal/sim/synthetic_multi_pivot.h"
#include "ciscal/solvers/landmark_digitization.h"
#include "ciscal/solvers/point_uncertainty.h"
#include "ciscal/solvers/registration.h"

namespace ciscal {

// The scenario: transits, pauses, short slips, 10% slipped frames,
// a revisit of the first post.
inline MultiPivotScenario DoneWhenScenario() {
  MultiPivotScenario s;
  s.num_posts = 4;
  s.revisit_first = true;
  s.slipped_fraction = 0.1;
  return s;
}

// Poses as a tracker reports them: the tool definition registered to the
// measured markers (so the tip is in the truth's tool frame).
inline std::vector<Rigid3> TrackerPoses(const MultiPivotRecording& recording) {
  std::vector<Rigid3> poses;
  for (const PointCloud& frame : recording.frames) {
    poses.push_back(
        Register(RegistrationMethod::kHorn, recording.geometry, frame));
  }
  return poses;
}

inline DigitizationOptions OptionsFor(const MultiPivotRecording& recording) {
  DigitizationOptions options;
  options.episodes.frame_rate_hz = recording.rate_hz;
  return options;
}

// Inside the 95% ellipsoid: (x - truth)^T C^-1 (x - truth) at most the
// quantile its semi-axes were drawn at.
inline bool Covers(const PointUncertainty& u, const Vec3& error) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(u.covariance);
  const double axis = u.semi_axes_95_mm.maxCoeff();
  const double quantile = axis * axis / eigen.eigenvalues().maxCoeff();
  return error.dot(u.covariance.inverse() * error) <= quantile;
}

}  // namespace ciscal

#endif  // CISCAL_TESTS_MULTI_PIVOT_SUPPORT_H_
