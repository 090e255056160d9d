#ifndef CISCAL_SOLVERS_PIVOT_ALGEBRAIC_H_
#define CISCAL_SOLVERS_PIVOT_ALGEBRAIC_H_

#include <vector>

#include "core/point_cloud.h"

namespace ciscal {

struct PivotOptions {
  int min_frames = 3;
  // The largest angle between two frames' orientations must reach this; 15
  // degrees is what PLUS asks for.
  double min_rotation_deg = 15.0;
};

struct PivotResult {
  Vec3 tip = Vec3::Zero();   // probe coordinates
  Vec3 post = Vec3::Zero();  // tracker coordinates
  // |F_k tip - post| per frame, and their RMS and maximum (mm).
  std::vector<double> frame_residuals_mm;
  double rms_mm = 0.0;
  double max_mm = 0.0;
  double rotation_spread_deg = 0.0;
};

// The largest angle (degrees) between the orientations of any two poses.
double RotationSpreadDeg(const std::vector<Rigid3>& poses);

// Throws InputError unless there are enough frames with enough rotation, in
// more than one direction (rotations about a single axis leave the tip
// unobservable); returns the rotation spread (degrees).
double CheckPivotPoses(const std::vector<Rigid3>& poses,
                       const PivotOptions& options);

// Fills the per-frame residuals |F_k tip - post| and their statistics.
void ComputePivotResiduals(const std::vector<Rigid3>& poses,
                           PivotResult* result);

// Algebraic one-step pivot calibration: with F_k = (R_k, p_k) the probe's
// pose in frame k, F_k tip = post, so
//   [R_k  -I] [tip; post] = -p_k   for every k,
// solved in the least-squares sense by SVD (the method of the PA1 report,
// PLUS, IGSTK and scikit-surgery). Refuses (InputError) too few frames, too
// little rotation, or rotation about one axis only (rank-deficient system),
// saying what was seen and what is needed.
PivotResult SolvePivotAlgebraic(const std::vector<Rigid3>& poses,
                                const PivotOptions& options = {});

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_PIVOT_ALGEBRAIC_H_
