#ifndef CISCAL_CALIB_PIVOT_CALIBRATION_H_
#define CISCAL_CALIB_PIVOT_CALIBRATION_H_

#include <optional>
#include <string>

#include "ciscal/calib/pivot_recording.h"
#include "ciscal/calib/spin_calibration.h"
#include "ciscal/solvers/methods/pivot_methods.h"
#include "ciscal/solvers/pivot/recording_hygiene.h"

namespace ciscal {

// The one pivot calibration call: CalibratePivot(ReadPivotRecording(...),
// {}) is what `pivot_app` prints with no flags, and every app reads its
// flags' defaults from CalibrationOptions{}.
//
// Its default: the robust estimate (docs/pivot-calibration.md): a consensus
// over frames starts the model that suits the recording (the joint marker
// model on markers, the pose model on poses), refined with the
// arctan loss at a scale chosen from the data (the 99.9% radius of the
// inlier noise), with the honest (correlation-aware, tracker-aware)
// uncertainty.

// The options the methods take (PivotCalibrationOptions), with the
// product's defaults: the arctan loss at an automatic scale.
PivotCalibrationOptions DefaultPivotCalibrationOptions();

struct CalibrationOptions {
  // robust: the consensus, then `model` with the robust loss at an
  // automatic scale; horn: the closed form (per-frame registration,
  // algebraic pivot); ceres: the closed form refined with `model`; or any
  // id of PivotMethods().
  std::string method = "robust";
  // Model of robust and ceres: pose or markers; empty: markers for marker
  // recordings, pose for pose recordings.
  std::string model;
  PivotCalibrationOptions pivot = DefaultPivotCalibrationOptions();
  // The tracker whose error field enters the total uncertainty: one of
  // TrackerNames(); auto: polaris_spectra for a pose recording, none for
  // marker recordings (the course's simulated data); empty: the accuracy
  // set in pivot.tracker.
  std::string tracker = "auto";
  // Pose recordings: the tool's origin must move at least this far between
  // two frames (0: no check), besides pivot.pivot.min_rotation_deg.
  double min_translation_mm = 2.0;
  // A spin recording's motion checks (the smallest twist accepted, ...).
  SpinOptions spin;

  // Throws InputError, naming the option, on an invalid value or an
  // unknown method, model or tracker.
  void Validate() const;
};

// The loss scale as the user gives it (pivot_app --loss_scale): "auto"
// chooses it from the data, else a number of mm. Throws InputError
// otherwise.
void SetLossScale(const std::string& text, CalibrationOptions* options);

// A tracker accuracy in mm given by the user, which overrides the named
// tracker's (pivot_app --tracker_accuracy_mm): negative keeps the name's; a
// NaN is kept for Validate to refuse. Throws InputError on an unknown name.
void OverrideTrackerAccuracy(double accuracy_mm, CalibrationOptions* options);

// The registry method `options` name for a recording of this kind.
const PivotMethodInfo& CalibrationMethod(const CalibrationOptions& options,
                                         bool pose_recording);

// options.pivot with the tracker resolved for a recording of this kind.
PivotCalibrationOptions MethodOptions(const CalibrationOptions& options,
                                      bool pose_recording);

struct PivotCalibration {
  const PivotMethodInfo* method = nullptr;
  PivotCalibrationOptions options;  // as the method ran
  // Rejected frames numbered as in the source; the marker model on a pose
  // recording with markers reports the tip in the tracker's tool frame.
  PivotEstimate estimate;
  // Static and transit frames (numbered as in the source) of a pose-model
  // estimate, gated by the noise of its residuals; the marker model's
  // poses meet the post exactly, so it has none to judge by.
  std::optional<RecordingHygiene> hygiene;
  // With the recording's spin recording: the shaft axis and tool-tip frame.
  std::optional<SpinCalibration> spin;
};

// Validates the options, refuses a static or barely rotated pose recording
// (InputError), runs the method on the recording's markers or poses and
// adds the hygiene and the spin calibration.
PivotCalibration CalibratePivot(const PivotRecording& recording,
                                const CalibrationOptions& options = {});

// The method alone on the recording's markers or poses (no quality check,
// no hygiene, no spin): what compare_app runs per method.
PivotEstimate EstimatePivotFromRecording(
    const PivotRecording& recording, const PivotMethodInfo& method,
    const PivotCalibrationOptions& options);

// Refuses a static or barely rotated pose recording before solving:
// throws InputError.
void CheckPoseRecordingQuality(const std::vector<Rigid3>& poses,
                               const CalibrationOptions& options);

}  // namespace ciscal

#endif  // CISCAL_CALIB_PIVOT_CALIBRATION_H_
