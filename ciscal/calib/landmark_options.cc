#include "ciscal/calib/landmark_options.h"

#include "ciscal/core/error.h"
#include "ciscal/solvers/optim/robust_loss.h"
#include "ciscal/solvers/registration/registration.h"

namespace ciscal {

void ApplyCalibrationToDigitization(const CalibrationOptions& calibration,
                                    bool pose_recording,
                                    DigitizationOptions* options) {
  if (calibration.method != "robust") {
    throw InputError(
        "--pivots runs the robust pose model (--model=pose) or marker model "
        "(--model=markers); it takes no --method");
  }
  // The single pivot's default: markers for marker recordings; a known tip
  // goes with the pose model.
  options->model = !calibration.model.empty()
                       ? ParseDigitizationModel(calibration.model)
                       : (!pose_recording && !options->solve.known_tip
                              ? DigitizationModel::kMarkers
                              : DigitizationModel::kPose);
  const PivotCalibrationOptions resolved =
      MethodOptions(calibration, pose_recording);
  options->solve.loss = resolved.refine.loss;
  options->solve.auto_scale = resolved.robust.auto_scale;
  options->solve.tracker = resolved.tracker;
  options->Validate();
}

LandmarkRegistrationOptions MakeLandmarkRegistrationOptions(
    const RegistrationRequest& request) {
  if (request.targets_frame != "fixed" && request.targets_frame != "moving") {
    throw InputError("unknown --targets_frame \"" + request.targets_frame +
                     "\"; valid: fixed, moving");
  }
  if (!request.refine && request.loss != "trivial") {
    throw InputError("--loss goes with --refine");
  }
  if (!(request.outlier_factor > 1.0)) {
    throw InputError("--outlier_factor must be above 1");
  }
  LandmarkRegistrationOptions options;
  options.registration.method = ParseRegistrationMethod(request.registration);
  options.registration.refine = request.refine;
  options.registration.refine_options.loss.type = ParseLossType(request.loss);
  options.registration.refine_options.loss.scale_mm = request.loss_scale_mm;
  options.exclude_outliers = request.exclude_outliers;
  options.outlier_rule.factor = request.outlier_factor;
  options.fle_rms_mm = request.fle_mm;
  options.targets_in_moving = request.targets_frame == "moving";
  options.registration.Validate();
  return options;
}

}  // namespace ciscal
