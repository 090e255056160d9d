#ifndef CISCAL_SOLVERS_POSE_SPREAD_H_
#define CISCAL_SOLVERS_POSE_SPREAD_H_

#include <vector>

#include "ciscal/core/point_cloud.h"

namespace ciscal {

// How far a pose recording turned and moved:
//   rotation_deg   = max_{i,j} angle(R_i^T R_j)
//                  = acos((min_{i,j} trace(R_i^T R_j) - 1) / 2),
//   translation_mm = max_{i,j} |t_i - t_j|,
// the diameters of the orientations (under the chordal metric
// |R_i - R_j|_F^2 = 6 - 2 trace(R_i^T R_j)) and of the positions, found by a
// branch and bound over k-d trees (pose_spread.cc) that compares each pose
// with the few others that can still beat the best pair found, O(N log N) on
// pivot recordings (10^6 frames: about 3 s) instead of N^2 / 2 pairs.
// translation_mm is exact, bit for bit the all-pairs maximum. rotation_deg
// is too below kRotationSpreadExactBelowDeg; above it, it lies within
// kRotationSpreadToleranceDeg below the true maximum (near 180 degrees no
// bound can prune, see pose_spread.cc). So a check against a threshold up to
// 178.99 degrees is decided exactly.
constexpr double kRotationSpreadExactBelowDeg = 179.0;
constexpr double kRotationSpreadToleranceDeg = 0.01;

struct PoseSpread {
  double rotation_deg = 0.0;
  double translation_mm = 0.0;
};

PoseSpread MeasurePoseSpread(const std::vector<Rigid3>& poses);
double MaxRotationAngleDeg(const std::vector<Rigid3>& poses);
double MaxTranslationDistanceMm(const std::vector<Rigid3>& poses);

// The same by comparing all pairs, O(N^2): the definition, for tests and as
// the benchmarks' baseline.
PoseSpread MeasurePoseSpreadAllPairs(const std::vector<Rigid3>& poses);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_POSE_SPREAD_H_
