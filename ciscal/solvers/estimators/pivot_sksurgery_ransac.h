#ifndef CISCAL_SOLVERS_PIVOT_SKSURGERY_RANSAC_H_
#define CISCAL_SOLVERS_PIVOT_SKSURGERY_RANSAC_H_

#include <cstdint>
#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/pivot/pivot_algebraic.h"

namespace ciscal {

// A peer baseline: scikit-surgerycalibration's RANSAC pivot calibration,
// pivot_calibration_with_ransac in sksurgerycalibration/algorithms/pivot.py
// (SciKit-Surgery/scikit-surgerycalibration), with the defaults of its
// pivot_calibration(..., {"method": "ransac"}): for `iterations` rounds,
// draw 3 distinct frames, solve the algebraic one-step pivot on them
// (skipping the round when its rank check fails: a singular value of the
// 9 x 6 system below 0.01), count the frames with |F_k tip - post| strictly
// below `threshold_mm`, and when their share strictly exceeds
// `consensus_fraction` and their number the best so far, refit the algebraic
// pivot on them; no early exit. Fails when no round reached the consensus.
// The one difference: indices come from a seeded std::mt19937_64, not
// Python's `random`, so samples differ from a Python run with the same seed.
struct SksurgeryRansacOptions {
  int iterations = 10;
  double threshold_mm = 4.0;
  double consensus_fraction = 0.25;
  uint64_t seed = 1;
};

struct SksurgeryRansacResult {
  PivotResult pivot;  // the refit on the best inliers; residuals of all frames
  std::vector<int> inlier_frames;  // ascending
  int skipped_rounds = 0;          // rank check failed
};

// Throws InputError on bad options, fewer than 3 frames, or when no round
// reached the consensus (as scikit-surgery raises ValueError).
SksurgeryRansacResult SolvePivotSksurgeryRansac(
    const std::vector<Rigid3>& poses,
    const SksurgeryRansacOptions& options = {});

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_PIVOT_SKSURGERY_RANSAC_H_
