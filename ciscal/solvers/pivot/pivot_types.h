#ifndef CISCAL_SOLVERS_PIVOT_TYPES_H_
#define CISCAL_SOLVERS_PIVOT_TYPES_H_

#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/optim/loss_scale.h"
#include "ciscal/solvers/optim/refine_options.h"
#include "ciscal/solvers/pivot/pivot_uncertainty_types.h"
#include "ciscal/solvers/registration/point_uncertainty.h"
#include "ciscal/solvers/registration/registration.h"

namespace ciscal {

// What a pivot recording must show before it is calibrated.
struct PivotOptions {
  int min_frames = 3;
  // The largest angle between two frames' orientations must reach this; 15
  // degrees is what PLUS asks for.
  double min_rotation_deg = 15.0;

  // Throws InputError unless min_frames >= 0 and min_rotation_deg is in
  // [0, 180].
  void Validate() const;
};

struct PivotResult {
  Vec3 tip = Vec3::Zero();   // probe coordinates
  Vec3 post = Vec3::Zero();  // tracker coordinates
  // The model's residual per frame, and their RMS and maximum (mm): for the
  // pose-level methods |F_k tip - post|, for the marker model the frame's
  // RMS marker distance (PivotEstimate::residual says which).
  std::vector<double> frame_residuals_mm;
  double rms_mm = 0.0;
  double max_mm = 0.0;
  double rotation_spread_deg = 0.0;
};

// What the frame residuals of a result measure.
enum class PivotResidual {
  kTipToPost,       // |F_k tip - post|
  kMarkerDistance,  // RMS over the frame's markers of the model's residual
};

// A pivot calibration with its uncertainty, filled the same way by every
// method so that they can be compared side by side.
struct PivotEstimate {
  // tip (probe coordinates), post (tracker coordinates), rotation spread and
  // the model's per-frame residuals: |F_k tip - post| for the pose-level
  // methods; for the marker model, where F_k tip = post holds by
  // construction, the RMS over the frame's markers of
  // |G_kj - (R_k (g_j - tip) + post)|. rms_mm and max_mm summarise them.
  PivotResult pivot;
  PivotResidual residual = PivotResidual::kTipToPost;
  PointUncertainty tip;
  PointUncertainty post;
  // Standard deviation (mm) of one residual component: of F_k tip - post for
  // the pose-level methods, of a marker coordinate for the marker model.
  // Given (RefineOptions::noise_sigma_mm) or estimated.
  double noise_sigma_mm = 0.0;
  bool noise_estimated = true;
  // Frames the method rejected (robust weight below kRejectedWeight, or
  // dropped by the method's own rule), ascending.
  std::vector<int> rejected_frames;
  SolverStats solver;  // zero iterations for the closed forms
  // The probe's marker geometry g_j and per-frame poses F_k the estimate
  // used (Horn's for the closed form and the pose model, refined for the
  // marker model; no geometry for a pose recording).
  PointCloud geometry;
  std::vector<Rigid3> poses;
  // The pose model's tool-frame metric S
  // (ciscal/solvers/uncertainty/pivot_pose_metric.h): its residual is S R_k^T
  // (F_k tip - post); the identity for the isotropic model and every other
  // method.
  Eigen::Matrix3d pose_metric = Eigen::Matrix3d::Identity();
  // The headline uncertainty: correlation-aware within this recording, and
  // total with the tracker's error field; tip and post above are the
  // independent-noise ones. Filled by the registry (pivot_methods.h).
  HonestUncertainty honest;
  // The loss scale and consensus of the methods that choose them from the
  // data (ciscal/solvers/estimators/pivot_robust.h).
  RobustReport robust;
  // The robust pose model's check of its tool-frame weighting
  // (ciscal/solvers/uncertainty/pose_metric_check.h); done = false for other
  // methods.
  PoseMetricCheck metric_check;
};

// The robust method's settings (ciscal/solvers/estimators/pivot_robust.h),
// beside the loss in RefineOptions: with `auto_scale` the loss scale comes from
// the data and refine.loss.scale_mm is not used (the apps' default; off here,
// so that library callers and benchmarks get the scale they set).
struct RobustSettings {
  bool auto_scale = false;
  uint64_t seed = 1;  // of the consensus over frames
  // The robust pose model checks its tool-frame weighting against the
  // isotropic fit at this level
  // (ciscal/solvers/uncertainty/pose_metric_check.h); 0: no check.
  double metric_check_level = 1e-3;
};

// Every option of a pivot calibration, as the registry's methods
// (ciscal/solvers/methods/pivot_methods.h) take them; the apps copy their flags
// into it, and every entry point calls Validate() before any work.
struct PivotCalibrationOptions {
  PivotOptions pivot;
  RefineOptions refine;  // loss, iterations, noise sigma, covariance
  // Per-frame registration of the probe's markers (marker recordings).
  RegistrationMethod registration = RegistrationMethod::kHorn;
  // The tracker's error field, added to every estimate's total uncertainty
  // (accuracy 0: none).
  TrackerErrorModel tracker;
  RobustSettings robust;

  // Throws InputError, naming the option, on any invalid value.
  void Validate() const;
};

// The headline uncertainty of an estimate: the honest (total) one when
// there is one, else the independent-noise one.
const PointUncertainty& HeadlineTip(const PivotEstimate& estimate);
const PointUncertainty& HeadlinePost(const PivotEstimate& estimate);

// The radius of a 95% confidence ellipsoid (its largest semi-axis); NaN
// when the uncertainty is not valid.
double Radius95(const PointUncertainty& uncertainty);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_PIVOT_TYPES_H_
