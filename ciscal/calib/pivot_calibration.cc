#include "ciscal/calib/pivot_calibration.h"

#include <cmath>
#include <cstdlib>
#include <utility>
#include <vector>

#include "ciscal/core/error.h"
#include "ciscal/solvers/pivot/pivot_consensus.h"
#include "ciscal/solvers/pivot/pose_quality.h"
#include "ciscal/solvers/uncertainty/tool_frame.h"
#include "ciscal/solvers/uncertainty/tracker_error_model.h"

namespace ciscal {
namespace {

std::optional<RecordingHygiene> Hygiene(const PivotRecording& recording,
                                        const PivotEstimate& estimate) {
  if (estimate.residual != PivotResidual::kTipToPost ||
      estimate.poses.size() < 3) {
    return std::nullopt;
  }
  const NoiseScale noise = EstimatePoseNoise(estimate.poses, estimate.pivot.tip,
                                             estimate.pivot.post);
  RecordingHygiene hygiene = CheckRecordingHygiene(
      estimate.poses, estimate.pivot.tip, estimate.pivot.post, noise.sigma_mm,
      noise.Radius(0.999));
  hygiene.static_frames = recording.SourceFrames(hygiene.static_frames);
  hygiene.transit_frames = recording.SourceFrames(hygiene.transit_frames);
  return hygiene;
}

}  // namespace

PivotCalibrationOptions DefaultPivotCalibrationOptions() {
  PivotCalibrationOptions options;
  options.refine.loss.type = LossType::kArctan;
  options.robust.auto_scale = true;
  return options;
}

void CalibrationOptions::Validate() const {
  if (!tracker.empty() && tracker != "auto") TrackerAccuracyMm(tracker);
  if (!(min_translation_mm >= 0.0) || !std::isfinite(min_translation_mm)) {
    throw InputError("min_translation_mm must be a finite number >= 0");
  }
  spin.Validate();
  CalibrationMethod(*this, /*pose_recording=*/false);
  MethodOptions(*this, /*pose_recording=*/true).Validate();
}

void SetLossScale(const std::string& text, CalibrationOptions* options) {
  options->pivot.robust.auto_scale = text == "auto";
  if (options->pivot.robust.auto_scale) return;
  char* end = nullptr;
  options->pivot.refine.loss.scale_mm = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0') {
    throw InputError("--loss_scale must be auto or a number of mm, got \"" +
                     text + "\"");
  }
}

void OverrideTrackerAccuracy(double accuracy_mm, CalibrationOptions* options) {
  if (accuracy_mm < 0.0) return;
  if (!options->tracker.empty() && options->tracker != "auto") {
    TrackerAccuracyMm(options->tracker);  // a valid name all the same
  }
  options->tracker.clear();
  options->pivot.tracker.accuracy_mm = accuracy_mm;
}

const PivotMethodInfo& CalibrationMethod(const CalibrationOptions& options,
                                         bool pose_recording) {
  if (options.method == "horn") return FindPivotMethod("algebraic");
  if (options.method != "ceres" && options.method != "robust") {
    std::string valid = "robust, horn, ceres";
    for (const PivotMethodInfo& method : PivotMethods()) {
      if (options.method == method.id) {
        if (!options.model.empty()) {
          throw InputError("--model goes with --method=robust or ceres");
        }
        return method;
      }
      valid += std::string(", ") + method.id;
    }
    throw InputError("unknown --method \"" + options.method +
                     "\"; valid: " + valid);
  }
  const std::string model = !options.model.empty()
                                ? options.model
                                : (pose_recording ? "pose" : "markers");
  if (model != "pose" && model != "markers") {
    throw InputError("unknown --model \"" + model + "\"; valid: pose, markers");
  }
  return FindPivotMethod(options.method == "robust" ? "robust_" + model
                                                    : model);
}

PivotCalibrationOptions MethodOptions(const CalibrationOptions& options,
                                      bool pose_recording) {
  PivotCalibrationOptions resolved = options.pivot;
  if (!options.tracker.empty()) {
    resolved.tracker.accuracy_mm =
        TrackerAccuracyMm(options.tracker != "auto"
                              ? options.tracker
                              : (pose_recording ? "polaris_spectra" : "none"));
  }
  return resolved;
}

void CheckPoseRecordingQuality(const std::vector<Rigid3>& poses,
                               const CalibrationOptions& options) {
  PoseQualityOptions quality;
  quality.pivot = options.pivot.pivot;
  quality.min_translation_mm = options.min_translation_mm;
  CheckPoseQuality(MeasurePoseQuality(poses), quality);
}

PivotEstimate EstimatePivotFromRecording(
    const PivotRecording& recording, const PivotMethodInfo& method,
    const PivotCalibrationOptions& options) {
  const bool use_markers =
      recording.poses.empty() ||
      (method.needs == PivotInputKind::kMarkers && !recording.frames.empty());
  PivotEstimate estimate =
      use_markers ? EstimatePivot(method, recording.frames, options)
                  : EstimatePivotFromPoses(method, recording.poses, options);
  // The frames' numbers in the source, and the poses that have markers.
  std::vector<int> numbers = recording.frame_numbers;
  if (use_markers && !recording.poses.empty()) {
    std::vector<Rigid3> poses;
    numbers.clear();
    for (int pose : recording.marker_poses) {
      poses.push_back(recording.poses[pose]);
      if (!recording.frame_numbers.empty()) {
        numbers.push_back(recording.frame_numbers[pose]);
      }
    }
    // The model's own frame to the tool frame the tracker's poses use.
    MoveTipToToolFrame(poses, recording.frames, &estimate);
  }
  // Report rejected frames by the source's numbering.
  if (!numbers.empty()) {
    for (int& frame : estimate.rejected_frames) frame = numbers[frame];
  }
  return estimate;
}

PivotCalibration CalibratePivot(const PivotRecording& recording,
                                const CalibrationOptions& options) {
  options.Validate();
  const bool pose_recording = recording.is_pose_recording();
  if (recording.spin && !pose_recording) {
    throw InputError(
        "--spin needs the pivot from --poses: the spin recording's tool "
        "frame must be the tracker's, as the pivot's");
  }
  if (pose_recording) CheckPoseRecordingQuality(recording.poses, options);
  PivotCalibration calibration;
  calibration.method = &CalibrationMethod(options, pose_recording);
  calibration.options = MethodOptions(options, pose_recording);
  calibration.estimate = EstimatePivotFromRecording(
      recording, *calibration.method, calibration.options);
  calibration.hygiene = Hygiene(recording, calibration.estimate);
  if (recording.spin) {
    calibration.spin = CalibrateSpin(
        *recording.spin, calibration.estimate.pivot.tip, options.spin);
  }
  return calibration;
}

}  // namespace ciscal
