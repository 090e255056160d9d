#include "ciscal/solvers/registration/registration_leave_one_out.h"

#include <algorithm>
#include <cmath>

#include "ciscal/core/error.h"
#include "ciscal/solvers/registration/registration_error_theory.h"
#include "ciscal/solvers/registration/registration_input.h"

namespace ciscal {
namespace {

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace

std::vector<std::optional<double>> LeaveOneOutResiduals(
    const PointCloud& moving, const PointCloud& fixed,
    const PointRegistrationOptions& options) {
  CheckRegistrationInput(moving, fixed);
  std::vector<std::optional<double>> residuals(moving.size());
  for (int i = 0; i < moving.size(); ++i) {
    std::vector<int> others;
    for (int j = 0; j < moving.size(); ++j) {
      if (j != i) others.push_back(j);
    }
    const PointCloud m = SelectPoints(moving, others);
    const PointCloud f = SelectPoints(fixed, others);
    try {
      CheckRegistrationInput(m, f);
    } catch (const InputError&) {
      continue;  // too few or collinear without pair i
    }
    const PointRegistrationResult fit =
        RegisterPointPairs(m, f, SelectPairs(options, others));
    residuals[i] =
        (fit.moving_to_fixed * moving.point(i) - fixed.point(i)).norm();
  }
  return residuals;
}

OutlierExclusion ExcludeLeaveOneOutOutliers(
    const PointCloud& moving, const PointCloud& fixed,
    const PointRegistrationOptions& options, const OutlierRule& rule) {
  OutlierExclusion result;
  for (int i = 0; i < moving.size(); ++i) result.kept.push_back(i);
  while (static_cast<int>(result.kept.size()) >= rule.min_points) {
    const std::vector<std::optional<double>> loo = LeaveOneOutResiduals(
        SelectPoints(moving, result.kept), SelectPoints(fixed, result.kept),
        SelectPairs(options, result.kept));
    const PointCloud kept_fixed = SelectPoints(fixed, result.kept);
    std::vector<double> scaled(loo.size(), -1.0), available;
    int worst = -1;
    for (size_t k = 0; k < loo.size(); ++k) {
      if (!loo[k]) continue;
      std::vector<int> others;
      for (size_t j = 0; j < loo.size(); ++j) {
        if (j != k) others.push_back(static_cast<int>(j));
      }
      const double tre = PredictedTreRms(SelectPoints(kept_fixed, others),
                                         kept_fixed.point(k), 1.0);
      scaled[k] = *loo[k] / std::sqrt(1.0 + tre * tre);
      available.push_back(scaled[k]);
      if (worst < 0 || scaled[k] > scaled[worst]) worst = static_cast<int>(k);
    }
    if (worst < 0) break;
    const double ratio = scaled[worst] / Median(available);
    if (!(ratio > rule.factor && *loo[worst] > rule.floor_mm)) break;
    result.excluded.push_back(result.kept[worst]);
    result.excluded_residual_mm.push_back(*loo[worst]);
    result.excluded_ratio.push_back(ratio);
    result.kept.erase(result.kept.begin() + worst);
  }
  return result;
}

}  // namespace ciscal
