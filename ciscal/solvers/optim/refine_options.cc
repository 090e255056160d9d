#include "ciscal/solvers/optim/refine_options.h"

#include <cmath>

#include "ciscal/core/error.h"

namespace ciscal {

void RefineOptions::Validate() const {
  loss.Validate();
  if (max_iterations < 1) {
    throw InputError("the iteration limit must be >= 1, got " +
                     std::to_string(max_iterations));
  }
  // Above 1 km the squared sigma scaling a covariance is no measurement (and
  // 1e200 overflowed it to inf, which aborted on a CHECK).
  if (!(std::isfinite(noise_sigma_mm) && noise_sigma_mm >= 0.0 &&
        noise_sigma_mm <= 1e6)) {
    throw InputError(
        "the noise sigma must be a number of mm in [0, 1e6] (0 estimates it), "
        "got " +
        std::to_string(noise_sigma_mm));
  }
}

}  // namespace ciscal
