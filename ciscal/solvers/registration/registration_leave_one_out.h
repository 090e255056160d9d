#ifndef CISCAL_SOLVERS_REGISTRATION_LEAVE_ONE_OUT_H_
#define CISCAL_SOLVERS_REGISTRATION_LEAVE_ONE_OUT_H_

#include <optional>
#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/registration/point_registration.h"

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
// a time: with n >= min_points pairs, compute the leave-one-out residuals
// r_i and scale each by its expected size under isotropic FLE,
//   u_i = r_i / s_i,  s_i = sqrt(1 + TRE_{-i}(x_i)^2 / FLE^2)
// (E r_i^2 = FLE^2 + TRE_{-i}^2: pair i's own error plus the error at x_i
// of the fit without it, Fitzpatrick-West-Maurer's PredictedTreRms over the
// other n - 1; s_i depends on the geometry only), so that a landmark far
// out, whose r_i is larger anyway, is not taken for an outlier. The worst
// pair is excluded when
//   u_i > factor * median_j u_j  and  r_i > floor_mm,
// then the rule is applied again to the rest. For Gaussian FLE, |r_i| / s_i
// is FLE/sqrt(3) times a chi with 3 degrees of freedom, whose median is
// 1.538; factor 3 is then its 99.991% quantile, so a good pair is excluded
// with probability below 1e-4. Anisotropic FLE widens the spread: with
// sigma 0.39, 0.39, 1.03 mm per axis, 0.5% of the landmarks of clean
// problems were excluded (tests/landmark_registration_test.cc,
// OutlierRuleRates). The floor keeps round-off from excluding anything on
// noise-free data.
struct OutlierRule {
  double factor = 3.0;
  double floor_mm = 1e-6;
  int min_points = 5;  // never fewer than min_points - 1 pairs remain
};

struct OutlierExclusion {
  std::vector<int> kept;      // indices into the input pairs, ascending
  std::vector<int> excluded;  // in the order they were excluded
  // Per excluded pair: its leave-one-out residual r_i and u_i / median u.
  std::vector<double> excluded_residual_mm;
  std::vector<double> excluded_ratio;
};

OutlierExclusion ExcludeLeaveOneOutOutliers(
    const PointCloud& moving, const PointCloud& fixed,
    const PointRegistrationOptions& options, const OutlierRule& rule = {});

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_REGISTRATION_LEAVE_ONE_OUT_H_
