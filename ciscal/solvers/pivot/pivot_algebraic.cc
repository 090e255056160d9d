#include "ciscal/solvers/pivot/pivot_algebraic.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ciscal/core/error.h"
#include "ciscal/core/string_util.h"
#include "ciscal/solvers/pivot/pivot_normal_equations.h"
#include "ciscal/solvers/pivot/pose_spread.h"

namespace ciscal {
namespace {

// Rotations that all share one axis leave the tip's position along it
// unobservable: then (R_k - R_1) a = 0 for every k. The smallest singular
// value of the stacked R_k - R_1, relative to the largest, measures how far
// the rotations are from that, independently of how large they are. Marker
// noise lifts an exact 0: on synthetic recordings turned 31 degrees about one
// axis it was 3e-4, 7e-3 and 3e-2 with 0.005, 0.1 and 0.5 mm of noise, while
// pivots tilted and spun in two directions gave at least 0.27 (from +-0.5 to
// +-30 degrees, up to 0.5 mm of noise).
constexpr double kMinAxisRatio = 0.05;

}  // namespace

double CheckPivotPoses(const std::vector<Rigid3>& poses,
                       const PivotOptions& options) {
  options.Validate();
  if (static_cast<int>(poses.size()) < options.min_frames) {
    throw InputError("pivot calibration needs at least " +
                     std::to_string(options.min_frames) + " frames, got " +
                     std::to_string(poses.size()));
  }
  const double spread = MaxRotationAngleDeg(poses);
  if (spread < options.min_rotation_deg) {
    throw InputError(
        "too little rotation for pivot calibration: the probe turned through " +
        StringPrintf("%.2f", spread) + " degrees at most, at least " +
        StringPrintf("%.1f", options.min_rotation_deg) +
        " are needed (pivot the tool further about its tip)");
  }
  // The singular values of the stacked 3K x 3 matrix D of the R_k - R_1 are
  // the square roots of the eigenvalues of D^T D, summed in O(K) (a Jacobi
  // SVD of D took most of the closed form's time on 1151 frames); the ratio
  // tested, 0.05, is far above where squaring it loses precision.
  Eigen::Matrix3d gram = Eigen::Matrix3d::Zero();
  for (const Rigid3& pose : poses) {
    const Eigen::Matrix3d difference = pose.linear() - poses[0].linear();
    gram.noalias() += difference.transpose() * difference;
  }
  const Eigen::Vector3d eigenvalues =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(gram).eigenvalues();
  const double ratio =
      eigenvalues[2] > 0.0
          ? std::sqrt(std::max(0.0, eigenvalues[0]) / eigenvalues[2])
          : 0.0;
  if (ratio < kMinAxisRatio) {
    throw InputError(
        "pivot calibration is degenerate: the rotations (nearly) share one "
        "axis, so the tip's position along it cannot be found (smallest/"
        "largest singular value of R_k - R_1 " +
        StringPrintf("%.1e", ratio) + ", at least " +
        StringPrintf("%.2f", kMinAxisRatio) +
        " is needed); pivot the tool in two directions");
  }
  return spread;
}

void ComputePivotResiduals(const std::vector<Rigid3>& poses,
                           PivotResult* result) {
  result->frame_residuals_mm.clear();
  double sum_squares = 0.0;
  result->max_mm = 0.0;
  for (const Rigid3& pose : poses) {
    const double r = (pose * result->tip - result->post).norm();
    result->frame_residuals_mm.push_back(r);
    sum_squares += r * r;
    result->max_mm = std::max(result->max_mm, r);
  }
  result->rms_mm = poses.empty() ? 0.0 : std::sqrt(sum_squares / poses.size());
}

PivotResult SolvePivotAlgebraic(const std::vector<Rigid3>& poses,
                                const PivotOptions& options) {
  const double spread = CheckPivotPoses(poses, options);
  // The same optimum as the SVD of the stacked 3K x 6 system, in O(K) with
  // no 3K x 6 matrix (2.6 ms for the SVD on 1151 frames).
  PivotNormalEquations equations;
  for (const Rigid3& pose : poses) equations.Add(pose);
  PivotResult result;
  if (!equations.Solve(&result.tip, &result.post)) {
    throw InputError(
        "pivot calibration is degenerate: the rotations do not determine the "
        "tip");
  }
  result.rotation_spread_deg = spread;
  ComputePivotResiduals(poses, &result);
  return result;
}

}  // namespace ciscal
