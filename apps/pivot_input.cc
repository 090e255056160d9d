#include "apps/pivot_input.h"

#include <gflags/gflags.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <utility>

#include "ciscal/core/error.h"
#include "ciscal/core/pa1_io.h"
#include "ciscal/core/pose_io.h"
#include "ciscal/pa1/pa1_pipeline.h"
#include "ciscal/solvers/pose_quality.h"
#include "ciscal/solvers/probe_poses.h"
#include "ciscal/solvers/tool_frame.h"
#include "ciscal/solvers/tracker_error_model.h"

DEFINE_string(empivot, "", "EM pivot recording (PA1 empivot format).");
DEFINE_string(optpivot, "",
              "Optical pivot recording (PA1 optpivot format); needs "
              "--calbody. The post is reported in EM base coordinates.");
DEFINE_string(calbody, "",
              "Calibration body (PA1 calbody format) whose EM base markers "
              "d_i define the EM base frame for --optpivot.");
DEFINE_string(calreadings, "",
              "Calibration readings (PA1 calreadings format): with --calbody, "
              "fits an EM distortion correction and applies it to --empivot "
              "before the calibration.");
DEFINE_string(poses, "",
              "A pose recording (file or folder): 4x4 matrices, a PLUS "
              "sequence (.mha/.nrrd) or an NDI-style CSV.");
DEFINE_string(pose_format, "auto",
              "Format of --poses: auto, matrices, plus "
              "or csv.");
DEFINE_string(tool, "",
              "NDI ToolTracker CSV: the tool to calibrate, a part of its "
              "name, port or serial number (needed when the file holds "
              "several).");
DEFINE_string(transform, "",
              "PLUS sequences: the transform to read, e.g. StylusToReference "
              "(empty: the only one in the file).");
DEFINE_double(min_translation_mm, 2.0,
              "Pose recordings: the tool's origin must move at least this "
              "far between two frames (0 disables the check).");
DEFINE_string(registration, "horn",
              "Per-frame point-set registration: horn or svd.");
DEFINE_string(loss, "arctan",
              "Robust loss of the Ceres refinement: trivial (least squares), "
              "huber, softl1, cauchy, arctan, tukey, or tolerant (not an "
              "outlier loss: its weight grows with the residual; it ignores "
              "residuals below its scale).");
DEFINE_string(loss_scale, "auto",
              "Loss scale in mm: the residual at which the loss departs from "
              "least squares (pose model: |F_k tip - post|; marker model: a "
              "frame's RMS marker distance); auto chooses it from the data "
              "(the loss then rejects residuals outside the 99.9% radius of "
              "the inlier noise, estimated robustly).");
DEFINE_uint64(
    seed, 1,
    "Seed of the robust method's consensus over frames and of pa2_app's "
    "error budget (printed).");
DEFINE_double(loss_scale2, 1.0, "Second scale (mm) of the tolerant loss.");
DEFINE_double(noise_sigma, 0.0,
              "Noise standard deviation in mm used for the uncertainty; 0 "
              "estimates it from the residuals.");
DEFINE_int32(max_iterations, 100, "Iteration limit of the Ceres solver.");
DEFINE_double(min_rotation_deg, 15.0,
              "Smallest rotation spread (largest angle between two frames' "
              "orientations) a pivot recording must show.");
DEFINE_string(tracker, "auto",
              "Tracker whose spatially varying error enters the total "
              "uncertainty: none, polaris_vicra, polaris_spectra (0.25 mm "
              "RMS), polaris_vega (0.12 mm); auto: polaris_spectra for "
              "--poses, none for the PA1 inputs (simulated).");
DEFINE_double(tracker_accuracy_mm, -1.0,
              "The tracker's 3D RMS accuracy in mm; overrides --tracker "
              "(negative: --tracker's).");
DEFINE_double(tracker_correlation_mm, 200.0,
              "Correlation length (mm) of the tracker's error field.");

namespace ciscal {

PivotCalibrationOptions CalibrationOptionsFromFlags() {
  PivotCalibrationOptions options;
  options.registration = ParseRegistrationMethod(FLAGS_registration);
  options.refine.loss.type = ParseLossType(FLAGS_loss);
  options.robust.auto_scale = FLAGS_loss_scale == "auto";
  if (!options.robust.auto_scale) {
    char* end = nullptr;
    options.refine.loss.scale_mm = std::strtod(FLAGS_loss_scale.c_str(), &end);
    if (FLAGS_loss_scale.empty() || *end != '\0') {
      throw InputError("--loss_scale must be auto or a number of mm, got \"" +
                       FLAGS_loss_scale + "\"");
    }
  }
  options.robust.seed = FLAGS_seed;
  options.refine.loss.scale2_mm = FLAGS_loss_scale2;
  options.refine.noise_sigma_mm = FLAGS_noise_sigma;
  options.refine.max_iterations = FLAGS_max_iterations;
  options.pivot.min_rotation_deg = FLAGS_min_rotation_deg;
  const std::string tracker =
      FLAGS_tracker != "auto"
          ? FLAGS_tracker
          : (FLAGS_poses.empty() ? "none" : "polaris_spectra");
  options.tracker.accuracy_mm = FLAGS_tracker_accuracy_mm >= 0.0
                                    ? FLAGS_tracker_accuracy_mm
                                    : TrackerAccuracyMm(tracker);
  options.tracker.correlation_length_mm = FLAGS_tracker_correlation_mm;
  return options;
}

namespace {

// Marker frames of the EM probe corrected with a distortion map fitted on
// the calibration frames; the fit and the extrapolation go into the notes.
void CorrectEmDistortion(const CalBody& calbody,
                         const std::vector<CalFrame>& calreadings,
                         RegistrationMethod registration, PivotInput* input) {
  EmCorrection correction =
      CorrectEmPivot(calbody, calreadings, input->frames, registration);
  const CorrectedFrames& corrected = correction.empivot;
  std::string description = DescribeDistortionFit(correction.fit);
  description.pop_back();  // the final newline
  input->notes.push_back(description);
  if (correction.fit.degree > 0 && corrected.num_outside > 0) {
    input->notes.push_back(
        std::to_string(corrected.num_outside) + " of " +
        std::to_string(corrected.num_points) +
        " markers lie outside the calibration volume (extrapolated), up to " +
        std::to_string(
            static_cast<int>(std::lround(corrected.max_outside_mm))) +
        " mm from it");
  }
  input->frames = std::move(correction.empivot.frames);
}

}  // namespace

PivotInput ReadPoseInput(const std::string& path) {
  PoseReadOptions options;
  options.format = ParsePoseFormat(FLAGS_pose_format);
  options.transform_name = FLAGS_transform;
  options.tool = FLAGS_tool;
  PoseRecording recording = ReadPoseRecording(path, options);
  PivotInput input;
  input.label = "tool";
  input.source =
      path + " (" + PoseFormatName(recording.format) +
      (recording.transform_name.empty() ? ""
                                        : ", " + recording.transform_name) +
      (recording.tool_name.empty() ? "" : ", tool " + recording.tool_name) +
      ")";
  const std::string skipped = DescribeSkipped(recording);
  if (!skipped.empty()) input.notes.push_back(skipped);
  input.poses = std::move(recording.poses);
  input.frames = std::move(recording.markers);
  input.marker_poses = std::move(recording.marker_poses);
  input.frame_numbers = std::move(recording.frame_indices);
  input.frame_ids = std::move(recording.frame_ids);
  input.notes.insert(input.notes.end(), recording.notes.begin(),
                     recording.notes.end());
  return input;
}

void CheckPoseRecordingQuality(const std::vector<Rigid3>& poses) {
  PoseQualityOptions quality;
  quality.pivot = CalibrationOptionsFromFlags().pivot;
  quality.min_translation_mm = FLAGS_min_translation_mm;
  CheckPoseQuality(MeasurePoseQuality(poses), quality);
}

PivotInput PivotInputFromFlags(RegistrationMethod registration) {
  const int given =
      !FLAGS_empivot.empty() + !FLAGS_optpivot.empty() + !FLAGS_poses.empty();
  if (given != 1) {
    throw InputError(
        "give exactly one recording: --empivot=FILE, --optpivot=FILE with "
        "--calbody=FILE, or --poses=FILE_OR_DIR");
  }
  if (!FLAGS_poses.empty()) {
    PivotInput input = ReadPoseInput(FLAGS_poses);
    CheckPoseRecordingQuality(input.poses);
    return input;
  }
  PivotInput input;
  if (!FLAGS_empivot.empty()) {
    input.label = "EM probe";
    input.source = FLAGS_empivot;
    input.frames = ReadEmPivot(FLAGS_empivot).frames;
    if (!FLAGS_calreadings.empty()) {
      if (FLAGS_calbody.empty()) {
        throw InputError("--calreadings needs --calbody=FILE");
      }
      input.label = "EM probe, distortion-corrected";
      input.source += " corrected with " + FLAGS_calreadings;
      CorrectEmDistortion(ReadCalBody(FLAGS_calbody),
                          ReadCalReadings(FLAGS_calreadings), registration,
                          &input);
    }
    return input;
  }
  if (FLAGS_calbody.empty()) {
    throw InputError("--optpivot needs --calbody=FILE (the EM base markers)");
  }
  input.label = "optical probe";
  input.source = FLAGS_optpivot + " with " + FLAGS_calbody;
  input.frames = OpticalProbeInEmBase(
      ReadCalBody(FLAGS_calbody), ReadOptPivot(FLAGS_optpivot), registration);
  return input;
}

std::vector<PivotInput> PivotInputsFromFileRoot(
    const std::string& root, RegistrationMethod registration) {
  const Pa1Input data = ReadPa1Input(root);
  std::vector<PivotInput> inputs(3);
  inputs[0].label = "EM probe";
  inputs[0].source = root + "-empivot.txt";
  inputs[0].frames = data.empivot.frames;
  inputs[1] = inputs[0];
  inputs[1].label = "EM probe, distortion-corrected";
  inputs[1].source += " corrected with " + root + "-calreadings.txt";
  CorrectEmDistortion(data.calbody, data.calreadings, registration, &inputs[1]);
  inputs[2].label = "optical probe";
  inputs[2].source = root + "-optpivot.txt";
  inputs[2].frames =
      OpticalProbeInEmBase(data.calbody, data.optpivot, registration);
  const std::string auxiliary = root + "-auxilliary1.txt";
  if (std::ifstream(auxiliary).good()) {
    const Auxiliary truth = ReadAuxiliary(auxiliary);
    inputs[0].true_post = truth.em_post_actual;
    inputs[1].true_post = truth.em_post_actual;
    inputs[2].true_post = truth.opt_post_actual;
  }
  return inputs;
}

PivotEstimate EstimatePivotFromInput(const PivotInput& input,
                                     const PivotMethodInfo& method,
                                     const PivotCalibrationOptions& options) {
  const bool use_markers =
      input.poses.empty() ||
      (method.needs == PivotInputKind::kMarkers && !input.frames.empty());
  PivotEstimate estimate =
      use_markers ? EstimatePivot(method, input.frames, options)
                  : EstimatePivotFromPoses(method, input.poses, options);
  // The frames' numbers in the source, and the poses that have markers.
  std::vector<int> numbers = input.frame_numbers;
  if (use_markers && !input.poses.empty()) {
    std::vector<Rigid3> poses;
    numbers.clear();
    for (int pose : input.marker_poses) {
      poses.push_back(input.poses[pose]);
      if (!input.frame_numbers.empty()) {
        numbers.push_back(input.frame_numbers[pose]);
      }
    }
    // The model's own frame to the tool frame the tracker's poses use.
    MoveTipToToolFrame(poses, input.frames, &estimate);
  }
  // Report rejected frames by the source's numbering.
  if (!numbers.empty()) {
    for (int& frame : estimate.rejected_frames) frame = numbers[frame];
  }
  return estimate;
}

PivotInput DigitizationInput(PivotInput input, bool markers,
                             RegistrationMethod registration) {
  if (markers && input.frames.empty()) {
    throw InputError(
        "--model=markers needs the markers (--empivot, --optpivot, or an NDI "
        "CSV with marker columns); " +
        input.source + " has none");
  }
  if (input.poses.empty()) {
    input.poses = EstimateProbePoses(input.frames, registration).poses;
  } else if (markers) {
    PivotInput with_markers = input;
    with_markers.poses.clear();
    with_markers.frame_numbers.clear();
    with_markers.frame_ids.clear();
    for (int pose : input.marker_poses) {
      with_markers.poses.push_back(input.poses[pose]);
      if (!input.frame_numbers.empty()) {
        with_markers.frame_numbers.push_back(input.frame_numbers[pose]);
      }
      if (!input.frame_ids.empty()) {
        with_markers.frame_ids.push_back(input.frame_ids[pose]);
      }
    }
    return with_markers;
  }
  return input;
}

}  // namespace ciscal
