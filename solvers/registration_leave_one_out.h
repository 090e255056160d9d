#ifndef CISCAL_SOLVERS_REGISTRATION_LEAVE_ONE_OUT_H_
#define CISCAL_SOLVERS_REGISTRATION_LEAVE_ONE_OUT_H_

#include <optional>
#include <vector>

#include "core/point_cloud.h"
#include "solvers/point_registration.h"

namespace ciscal {

// Leave-one-out residuals of a paired-point registration:
//   r_i = |T_{-i} m_i - f_i|,
// T_{-i} registered (RegisterPointPairs, same options) on every pair but i.
// A point that fits only while it is in the fit has a large r_i and a
// small FRE residual: it pulled the fit towards itself. r_i is the
// prediction error at a landmark the fit did not see, i.e. a measured TRE
// plus that landmark's own localisation error (cross-validation; see e.g.
// Fitzpatrick & West 2001, "The distribution of target registration error
// in rigid-body point-based registration", IEEE TMI 20(9)).
// nullopt for a pair whose others are fewer than 3 or collinear.
std::vector<std::optional<double>> LeaveOneOutResiduals(
    const PointCloud& moving, const PointCloud& fixed,
    const PointRegistrationOptions& options);

// The outlier rule of register_app --exclude_outliers, applied one point at
// a time: with n >= min_points pairs, compute the leave-one-out residuals;
// the worst pair is excluded when its r_i exceeds
//   threshold = max(factor * median_j r_j, floor_mm);
// then repeat on the rest. For isotropic Gaussian localisation error and
// equal r_i variances, |r| is sigma_r times a chi with 3 degrees of freedom,
// whose median is 1.538 sigma_r; factor 3 is then its 99.991% quantile, so
// a good pair is excluded with probability below 1e-4. The floor keeps
// round-off from excluding anything on noise-free data.
struct OutlierRule {
  double factor = 3.0;
  double floor_mm = 1e-6;
  int min_points = 5;  // never fewer than min_points - 1 pairs remain
};

struct OutlierExclusion {
  std::vector<int> kept;      // indices into the input pairs, ascending
  std::vector<int> excluded;  // in the order they were excluded
  // Per excluded pair: its leave-one-out residual and the threshold then.
  std::vector<double> excluded_residual_mm;
  std::vector<double> threshold_mm;
};

OutlierExclusion ExcludeLeaveOneOutOutliers(
    const PointCloud& moving, const PointCloud& fixed,
    const PointRegistrationOptions& options, const OutlierRule& rule = {});

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_REGISTRATION_LEAVE_ONE_OUT_H_
