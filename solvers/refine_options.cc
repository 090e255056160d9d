#include "solvers/refine_options.h"

#include <cmath>

#include "core/error.h"

namespace ciscal {

void RefineOptions::Validate() const {
  loss.Validate();
  if (max_iterations < 1) {
    throw InputError("the iteration limit must be >= 1, got " +
                     std::to_string(max_iterations));
  }
  if (!(std::isfinite(noise_sigma_mm) && noise_sigma_mm >= 0.0)) {
    throw InputError(
        "the noise sigma must be a number of mm >= 0 (0 estimates it), got " +
        std::to_string(noise_sigma_mm));
  }
}

}  // namespace ciscal
