#ifndef CISCAL_SOLVERS_SPIN_AXIS_PLUS_H_
#define CISCAL_SOLVERS_SPIN_AXIS_PLUS_H_

#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/spin/spin_types.h"

namespace ciscal {

// PLUS's spin calibration (vtkIGSIOSpinCalibrationAlgo, as PLUS and
// SlicerIGT's Pivot Calibration module run it; Ungi, Lasso and Fichtinger,
// Med Image Anal 33, 2016): with F_k the tool-to-tracker poses in time
// order and Q_k the rotation of F_k^-1 F_{k-1} (frame k-1's motion to frame
// k, in the tool frame: a rotation about the shaft axis for a pure spin),
//   A = sum_{k >= 1} (Q_k - I)^T (Q_k - I),
// the shaft axis a is the eigenvector of A's smallest eigenvalue lambda_0
// (|(Q_k - I) a| = 0 for a rotation about a), and PLUS's error is
// sqrt(lambda_0 / K) for K poses. (The issue writes sum (R_i - I)^T (R_i -
// I): PLUS's R_i are these consecutive relative rotations.)
//
// PLUS adds a pose to its buffer only when its orientation differs from the
// last one added by at least an input threshold: 0 in the algorithm
// (vtkIGSIOAbstractCalibrationAlgo), 5 degrees in SlicerIGT's Pivot
// Calibration module (DEFAULT_SPIN_INPUT_ORIENTATION_THRESHOLD_DEGREES).
//
// Each Q_k takes the tracker's orientation error of two frames, and the
// sum telescopes: at a steady spin rate the estimate's error depends on
// the first and last frames' errors only, not on K
// (ciscal/solvers/spin/spin_axis.h is the estimate that averages over every
// frame).
struct PlusSpinAxis {
  Vec3 axis = Vec3::Zero();  // unit, tool frame; sign as the eigensolver's
  double error = 0.0;        // sqrt(lambda_0 / K), PLUS's "error"
  Eigen::Matrix3d a_matrix = Eigen::Matrix3d::Zero();  // A
  SpinMotion motion;                                   // about `axis`
  int frames_used = 0;  // after the input threshold
};

// Throws InputError for too few frames (options.min_frames, after the input
// threshold) or too little spin (CheckSpinMotion about the estimated axis).
PlusSpinAxis EstimateSpinAxisPlus(const std::vector<Rigid3>& poses,
                                  const SpinOptions& options = {},
                                  double input_threshold_deg = 0.0);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_SPIN_AXIS_PLUS_H_
