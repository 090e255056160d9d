#include "ciscal/solvers/pivot/pivot_types.h"

#include <cmath>
#include <string>

#include "ciscal/core/error.h"

namespace ciscal {

void PivotOptions::Validate() const {
  if (min_frames < 0) {
    throw InputError("the minimum number of frames must be >= 0, got " +
                     std::to_string(min_frames));
  }
  if (!(min_rotation_deg >= 0.0 && min_rotation_deg <= 180.0)) {
    throw InputError(
        "the minimum rotation must be between 0 and 180 degrees, got " +
        std::to_string(min_rotation_deg));
  }
}

void PivotCalibrationOptions::Validate() const {
  pivot.Validate();
  refine.Validate();
  ValidateTrackerErrorModel(tracker);
  if (!(robust.metric_check_level >= 0.0 && robust.metric_check_level < 1.0)) {
    throw InputError("metric check level must lie in [0, 1)");
  }
}

const PointUncertainty& HeadlineTip(const PivotEstimate& estimate) {
  return estimate.honest.valid ? estimate.honest.tip : estimate.tip;
}
const PointUncertainty& HeadlinePost(const PivotEstimate& estimate) {
  return estimate.honest.valid ? estimate.honest.post : estimate.post;
}

double Radius95(const PointUncertainty& uncertainty) {
  return uncertainty.valid ? uncertainty.semi_axes_95_mm.maxCoeff() : NAN;
}

}  // namespace ciscal
