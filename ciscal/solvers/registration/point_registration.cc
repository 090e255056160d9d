#include "ciscal/solvers/registration/point_registration.h"

#include <cmath>

#include "ciscal/core/error.h"
#include "ciscal/solvers/registration/registration_input.h"
#include "ciscal/solvers/registration/registration_refine.h"

namespace ciscal {

void PointRegistrationOptions::Validate() const {
  if (refine) refine_options.Validate();
}

PointRegistrationResult RegisterPointPairs(
    const PointCloud& moving, const PointCloud& fixed,
    const PointRegistrationOptions& options) {
  options.Validate();
  CheckRegistrationInput(moving, fixed);
  if (!options.covariances.empty() &&
      static_cast<int>(options.covariances.size()) != moving.size()) {
    throw InputError(
        "registration: " + std::to_string(options.covariances.size()) +
        " covariances for " + std::to_string(moving.size()) + " point pairs");
  }
  PointRegistrationResult result;
  result.moving_to_fixed = Register(options.method, moving, fixed);
  if (options.refine) {
    PointNoise noise;
    noise.covariances = options.covariances;
    const RegistrationRefinement refined = RefineRegistration(
        moving, fixed, result.moving_to_fixed, options.refine_options, noise);
    result.moving_to_fixed = refined.transform;
    result.rejected_points = refined.rejected_points;
    result.solver = refined.solver;
  }
  double sum_squares = 0.0;
  for (int i = 0; i < moving.size(); ++i) {
    const double r =
        (result.moving_to_fixed * moving.point(i) - fixed.point(i)).norm();
    result.residuals_mm.push_back(r);
    sum_squares += r * r;
  }
  result.fre_rms_mm = std::sqrt(sum_squares / moving.size());
  return result;
}

PointCloud SelectPoints(const PointCloud& points,
                        const std::vector<int>& keep) {
  Eigen::Matrix3Xd selected(3, keep.size());
  for (size_t k = 0; k < keep.size(); ++k) {
    selected.col(k) = points.point(keep[k]);
  }
  return PointCloud(std::move(selected));
}

PointRegistrationOptions SelectPairs(const PointRegistrationOptions& options,
                                     const std::vector<int>& keep) {
  PointRegistrationOptions subset = options;
  if (!options.covariances.empty()) {
    subset.covariances.clear();
    for (int k : keep) subset.covariances.push_back(options.covariances[k]);
  }
  return subset;
}

}  // namespace ciscal
