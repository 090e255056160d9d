#include "ciscal/solvers/pivot_types.h"

#include <cmath>
#include <string>

#include "ciscal/core/error.h"
#include "ciscal/solvers/tracker_error_model.h"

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
}

}  // namespace ciscal
