#ifndef CISCAL_SOLVERS_DISTORTION_CORRECTION_H_
#define CISCAL_SOLVERS_DISTORTION_CORRECTION_H_

#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/distortion/bernstein_distortion.h"

namespace ciscal {

struct CorrectedFrames {
  std::vector<PointCloud> frames;  // true(x) of every measured point
  int num_points = 0;
  // Points outside the model's fitted box, where the polynomial is
  // extrapolated, and the largest distance of one from the box (mm).
  int num_outside = 0;
  double max_outside_mm = 0.0;
};

// Applies `model` to every point of every frame (e.g. an EM pivot
// recording's markers, before the pivot calibration), counting the points it
// extrapolates outside its fitted box; callers report them.
CorrectedFrames CorrectDistortion(const BernsteinDistortion& model,
                                  const std::vector<PointCloud>& frames);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_DISTORTION_CORRECTION_H_
