#ifndef CISCAL_SOLVERS_POINT_REGISTRATION_H_
#define CISCAL_SOLVERS_POINT_REGISTRATION_H_

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/optim/refine_options.h"
#include "ciscal/solvers/registration/registration.h"

namespace ciscal {

// Paired-point (landmark) registration, moving onto fixed:
//   min_{R,t} sum_i rho(e_i^T W_i e_i),  e_i = R m_i + t - f_i,
// closed form first (Horn 1987 or Arun/Umeyama SVD, W_i = I, rho(s) = s),
// then, with `refine`, RefineRegistration from it with the robust loss of
// `refine_options` and W_i = Sigma_i^-1 when per-pair covariances are given.
struct PointRegistrationOptions {
  RegistrationMethod method = RegistrationMethod::kHorn;
  bool refine = false;
  RefineOptions refine_options;  // its loss and iteration limit
  // Per pair, the covariance (mm^2, fixed coordinates) of its localisation
  // error e_i (both points' errors combined); empty: isotropic, equal.
  std::vector<Eigen::Matrix3d> covariances;

  // Throws InputError on bad refinement options.
  void Validate() const;
};

struct PointRegistrationResult {
  Rigid3 moving_to_fixed = Rigid3::Identity();
  std::vector<double> residuals_mm;   // |R m_i + t - f_i| per pair
  double fre_rms_mm = 0.0;            // sqrt(mean residual^2)
  std::vector<int> rejected_points;   // by the robust loss (refine only)
  std::optional<SolverStats> solver;  // refine only
};

// Throws InputError for mismatched counts, fewer than 3 pairs, collinear
// points (CheckRegistrationInput), covariances of the wrong number or not
// positive definite.
PointRegistrationResult RegisterPointPairs(
    const PointCloud& moving, const PointCloud& fixed,
    const PointRegistrationOptions& options);

// The points `keep` (indices) of `points`, in that order.
PointCloud SelectPoints(const PointCloud& points, const std::vector<int>& keep);
// `options` for the pairs `keep` only (their covariances).
PointRegistrationOptions SelectPairs(const PointRegistrationOptions& options,
                                     const std::vector<int>& keep);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_POINT_REGISTRATION_H_
