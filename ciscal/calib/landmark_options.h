#ifndef CISCAL_CALIB_LANDMARK_OPTIONS_H_
#define CISCAL_CALIB_LANDMARK_OPTIONS_H_

#include <string>

#include "ciscal/calib/pivot_calibration.h"
#include "ciscal/solvers/digitization/landmark_digitization.h"
#include "ciscal/solvers/registration/landmark_registration.h"

namespace ciscal {

// The landmark use cases' options as the programs (pivot_app --pivots,
// register_app) and the Python module name them, checked and turned into
// the solvers' options in one place.

// A digitizing run of `calibration`'s robust model on a recording of this
// kind: InputError unless the method is robust; the model from
// calibration.model, else markers for a marker recording without a known
// tip (options->solve.known_tip), else pose; the loss, its automatic scale
// and the tracker from the calibration; then DigitizationOptions::Validate.
void ApplyCalibrationToDigitization(const CalibrationOptions& calibration,
                                    bool pose_recording,
                                    DigitizationOptions* options);

// register_app's options: `registration` horn or svd, `loss` (with
// `refine` only) and its scale, the leave-one-out outlier rule, the FLE, and
// which point list the targets are in ("fixed" or "moving"); InputError on
// an unknown name or a value out of range.
struct RegistrationRequest {
  std::string registration = "horn";
  bool refine = false;
  std::string loss = "trivial";
  double loss_scale_mm =
      LandmarkRegistrationOptions().registration.refine_options.loss.scale_mm;
  bool exclude_outliers = LandmarkRegistrationOptions().exclude_outliers;
  double outlier_factor = LandmarkRegistrationOptions().outlier_rule.factor;
  double fle_mm = LandmarkRegistrationOptions().fle_rms_mm;
  std::string targets_frame = "fixed";
};
LandmarkRegistrationOptions MakeLandmarkRegistrationOptions(
    const RegistrationRequest& request);

}  // namespace ciscal

#endif  // CISCAL_CALIB_LANDMARK_OPTIONS_H_
