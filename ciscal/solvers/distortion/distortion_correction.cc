#include "ciscal/solvers/distortion/distortion_correction.h"

#include <algorithm>

namespace ciscal {

CorrectedFrames CorrectDistortion(const BernsteinDistortion& model,
                                  const std::vector<PointCloud>& frames) {
  CorrectedFrames result;
  result.frames.reserve(frames.size());
  for (const PointCloud& frame : frames) {
    for (int i = 0; i < frame.size(); ++i) {
      const double outside = DistanceOutside(model.box, frame.point(i));
      if (outside > 0.0) {
        ++result.num_outside;
        result.max_outside_mm = std::max(result.max_outside_mm, outside);
      }
    }
    result.num_points += frame.size();
    result.frames.emplace_back(model.Correct(frame.points()));
  }
  return result;
}

}  // namespace ciscal
