#include <gflags/gflags.h>

#include "apps/pivot_flags.h"
#include "ciscal/core/error.h"
#include "ciscal/solvers/uncertainty/tracker_error_model.h"

namespace {
const ciscal::CalibrationOptions kDefaults;
}  // namespace

DEFINE_double(min_translation_mm, kDefaults.min_translation_mm,
              "Pose recordings: the tool's origin must move at least this "
              "far between two frames (0 disables the check).");
DEFINE_string(registration,
              ciscal::RegistrationMethodName(kDefaults.pivot.registration),
              "Per-frame point-set registration: horn or svd.");
DEFINE_string(loss, ciscal::LossTypeToString(kDefaults.pivot.refine.loss.type),
              "Robust loss of the Ceres refinement: trivial (least squares), "
              "huber, softl1, cauchy, arctan, tukey, or tolerant (not an "
              "outlier loss: its weight grows with the residual; it ignores "
              "residuals below its scale).");
DEFINE_string(
    loss_scale,
    kDefaults.pivot.robust.auto_scale
        ? "auto"
        : std::to_string(kDefaults.pivot.refine.loss.scale_mm).c_str(),
    "Loss scale in mm: the residual at which the loss departs from "
    "least squares (pose model: |F_k tip - post|; marker model: a "
    "frame's RMS marker distance); auto chooses it from the data "
    "(the loss then rejects residuals outside the 99.9% radius of "
    "the inlier noise, estimated robustly).");
DEFINE_uint64(
    seed, kDefaults.pivot.robust.seed,
    "Seed of the robust method's consensus over frames and of pa2_app's "
    "error budget (printed).");
DEFINE_double(loss_scale2, kDefaults.pivot.refine.loss.scale2_mm,
              "Second scale (mm) of the tolerant loss.");
DEFINE_double(noise_sigma, kDefaults.pivot.refine.noise_sigma_mm,
              "Noise standard deviation in mm used for the uncertainty; 0 "
              "estimates it from the residuals.");
DEFINE_int32(max_iterations, kDefaults.pivot.refine.max_iterations,
             "Iteration limit of the Ceres solver.");
DEFINE_double(min_rotation_deg, kDefaults.pivot.pivot.min_rotation_deg,
              "Smallest rotation spread (largest angle between two frames' "
              "orientations) a pivot recording must show.");
DEFINE_string(tracker, kDefaults.tracker.c_str(),
              "Tracker whose spatially varying error enters the total "
              "uncertainty: none, polaris_vicra, polaris_spectra (0.25 mm "
              "RMS), polaris_vega (0.12 mm); auto: polaris_spectra for "
              "--poses, none for the PA1 inputs (simulated).");
DEFINE_double(tracker_accuracy_mm, -1.0,
              "The tracker's 3D RMS accuracy in mm; overrides --tracker "
              "(negative: --tracker's).");
DEFINE_double(tracker_correlation_mm,
              kDefaults.pivot.tracker.correlation_length_mm,
              "Correlation length (mm) of the tracker's error field.");

namespace ciscal {

CalibrationOptions CalibrationOptionsFromFlags() {
  CalibrationOptions options;
  PivotCalibrationOptions& pivot = options.pivot;
  pivot.registration = ParseRegistrationMethod(FLAGS_registration);
  pivot.refine.loss.type = ParseLossType(FLAGS_loss);
  SetLossScale(FLAGS_loss_scale, &options);
  pivot.robust.seed = FLAGS_seed;
  pivot.refine.loss.scale2_mm = FLAGS_loss_scale2;
  pivot.refine.noise_sigma_mm = FLAGS_noise_sigma;
  pivot.refine.max_iterations = FLAGS_max_iterations;
  pivot.pivot.min_rotation_deg = FLAGS_min_rotation_deg;
  options.tracker = FLAGS_tracker;
  OverrideTrackerAccuracy(FLAGS_tracker_accuracy_mm, &options);
  pivot.tracker.correlation_length_mm = FLAGS_tracker_correlation_mm;
  options.min_translation_mm = FLAGS_min_translation_mm;
  return options;
}

}  // namespace ciscal
