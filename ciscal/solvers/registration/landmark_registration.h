#ifndef CISCAL_SOLVERS_LANDMARK_REGISTRATION_H_
#define CISCAL_SOLVERS_LANDMARK_REGISTRATION_H_

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "ciscal/core/point_list_io.h"
#include "ciscal/solvers/registration/point_registration.h"
#include "ciscal/solvers/registration/registration_leave_one_out.h"

namespace ciscal {

// register_app's pipeline, on lists already read: pairs the landmarks,
// optionally excludes outliers, registers moving onto fixed
// (RegisterPointPairs), and reports FRE, per-pair and leave-one-out
// residuals and predicted TRE at targets:
// - isotropic FLE (Fitzpatrick, West, Maurer 1998, PredictedTreRms), with
//   <FLE^2> given or estimated from the FRE as <FRE^2> / (1 - 2/N);
// - with per-pair covariances, the first-order anisotropic prediction
//   (Danilchenko & Fitzpatrick 2011, PredictTreCovariances), weighted as
//   the fit was: W_i = Sigma_i^-1 for the refinement, I for the closed form.
// The robust loss's down-weighting is not in either prediction (both are
// first order about the least-squares fit of the kept pairs).
struct LandmarkRegistrationOptions {
  PointRegistrationOptions registration;  // its covariances are set here
  bool exclude_outliers = false;
  OutlierRule outlier_rule;
  double fle_rms_mm = 0.0;         // 0: estimated from the FRE
  bool targets_in_moving = false;  // else the targets are fixed coordinates
};

struct LandmarkPair {
  int moving = 0;     // index in the moving list
  int fixed = 0;      // index in the fixed list
  std::string label;  // empty when paired by order
};

struct TargetPrediction {
  std::string label;
  Vec3 fixed_mm = Vec3::Zero();  // the target in fixed coordinates
  double tre_rms_mm = 0.0;       // isotropic FLE (FWM 1998)
  // With covariances: Danilchenko & Fitzpatrick's covariance (mm^2, fixed
  // coordinates) and its RMS, sqrt(trace).
  std::optional<Eigen::Matrix3d> covariance_mm2;
  double tre_rms_anisotropic_mm = 0.0;
};

struct LandmarkRegistration {
  bool by_label = false;
  bool weighted = false;            // refined with W_i = Sigma_i^-1
  std::vector<LandmarkPair> pairs;  // every pair, before exclusion
  std::vector<std::string> unpaired_moving, unpaired_fixed;  // labels
  OutlierExclusion exclusion;  // indices into `pairs`; all kept without it
  // Over the kept pairs (exclusion.kept), in that order:
  PointRegistrationResult fit;
  std::vector<std::optional<double>> leave_one_out_mm;
  double fle_rms_mm = 0.0;
  bool fle_estimated = false;
  double predicted_fre_rms_mm = 0.0;  // sqrt(1 - 2/N) FLE
  std::vector<TargetPrediction> targets;
};

// Pairs by label when both lists are labelled (the labels both hold, in the
// moving list's order; the others are listed as unpaired), else by order
// (the counts must agree). `covariances` (may be null) are matched to the
// pairs by label when labelled, else by order. Throws InputError for
// unequal counts by order, no common labels, covariances that do not
// match the pairs, fewer than 3 pairs or collinear points, and a
// registration that fails.
LandmarkRegistration RegisterLandmarks(
    const PointList& moving, const PointList& fixed,
    const PointCovariances* covariances, const PointList* targets,
    const LandmarkRegistrationOptions& options);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_LANDMARK_REGISTRATION_H_
