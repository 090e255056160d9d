// pivot_app: pivot calibration of one tracked probe, closed form or refined
// with Ceres, with its uncertainty and a quality report.

#include <gflags/gflags.h>

#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "apps/app_main.h"
#include "apps/pivot_flags.h"
#include "ciscal/calib/digitization_report.h"
#include "ciscal/calib/landmark_options.h"
#include "ciscal/calib/pivot_report.h"
#include "ciscal/calib/pivot_report_html.h"
#include "ciscal/core/calibration_writers.h"
#include "ciscal/core/error.h"
#include "ciscal/core/pose_io.h"
#include "ciscal/core/text_reader.h"
#include "ciscal/solvers/digitization/landmark_digitization.h"

DEFINE_string(format, "text", "Output: text (for people) or json.");
DEFINE_string(report, "",
              "Also write the calibration report for people to FILE: one "
              "self-contained HTML page (residual per frame, rotation "
              "coverage, 95% regions, what to do next).");
DEFINE_string(pivots, "",
              "A landmark-digitizing recording (--poses, --empivot, "
              "--optpivot) that pivots on "
              "several points in turn: auto finds the pivot episodes and "
              "posts and solves one tip and all posts jointly; N requires N "
              "posts (ciscal/solvers/digitization/landmark_digitization.h).");
DEFINE_string(tip, "",
              "x,y,z: the tip (tool frame, mm) already known; with it the "
              "posts of a --pivots recording are just digitized.");
DEFINE_double(frame_rate_hz,
              ciscal::DigitizationOptions().episodes.frame_rate_hz,
              "--pivots: the recording's frame rate (poses carry no time).");
DEFINE_double(pivot_gate_mm, ciscal::DigitizationOptions().episodes.gate_mm,
              "--pivots: the tip stays within max(this, the 99.9% radius of "
              "its noise) of a point during an episode (PLUS: 1.5 mm).");
DEFINE_double(min_shaft_motion_mm,
              ciscal::DigitizationOptions().episodes.min_shaft_motion_mm,
              "--pivots: the tool origin moves at least this far during an "
              "episode of at least 1 s (PLUS: 30 mm).");

namespace ciscal {
namespace {

// --pivots=auto|N and --tip=x,y,z into the digitization's options, the
// loss from the shared flags.
DigitizationOptions DigitizationOptionsFromFlags(
    const CalibrationOptions& calibration, bool pose_recording) {
  DigitizationOptions options;
  if (FLAGS_pivots != "auto" && !FLAGS_pivots.empty()) {
    uint64_t n = 0;
    if (!ParseUnsignedInteger(FLAGS_pivots, &n) || n < 1 || n > 10000) {
      throw InputError(
          "--pivots must be auto or a number of posts >= 1, got \"" +
          FLAGS_pivots + "\"");
    }
    options.required_posts = static_cast<int>(n);
  }
  if (!FLAGS_tip.empty()) {
    Vec3 tip;
    const std::vector<std::string> parts = SplitAndTrim(FLAGS_tip, ',');
    for (int a = 0; a < 3; ++a) {
      if (parts.size() != 3 || !ParseFiniteDouble(parts[a], &tip(a))) {
        throw InputError("--tip must be x,y,z in mm, got \"" + FLAGS_tip +
                         "\"");
      }
    }
    options.solve.known_tip = tip;
  }
  options.episodes.frame_rate_hz = FLAGS_frame_rate_hz;
  options.episodes.gate_mm = FLAGS_pivot_gate_mm;
  options.episodes.min_shaft_motion_mm = FLAGS_min_shaft_motion_mm;
  ApplyCalibrationToDigitization(calibration, pose_recording, &options);
  return options;
}

// pivot_app --pivots: one tip and every post of a digitizing recording.
int RunDigitization(const CalibrationOptions& calibration,
                    const PivotRecordingSource& source,
                    const std::optional<OutputRequest>& output) {
  const DigitizationOptions options =
      DigitizationOptionsFromFlags(calibration, !source.poses.empty());
  const bool markers = options.model == DigitizationModel::kMarkers;
  const RegistrationMethod registration = calibration.pivot.registration;
  PivotRecording read = ReadPivotRecording(source, registration);
  if (read.is_pose_recording()) {
    CheckPoseRecordingQuality(read.poses, calibration);
  }
  const PivotRecording recording =
      DigitizationRecording(std::move(read), markers, registration);
  const LandmarkDigitization result =
      DigitizeLandmarks(recording.poses, options,
                        markers ? recording.frames : std::vector<PointCloud>());
  const std::string json = DigitizationReportJson(recording, options, result);
  std::cout << (FLAGS_format == "json"
                    ? json
                    : DigitizationReportText(recording, options, result));
  if (output) {
    std::cerr << WriteOutput(*output, result.estimate.tip,
                             DigitizationRmsMm(recording, result),
                             recording.source, json, source.Paths());
  }
  return 0;
}

int Run(const std::vector<std::string>& args) {
  CheckReportCommandLine(args, FLAGS_format);
  CalibrationOptions options = CalibrationOptionsFromFlags();
  MethodFromFlags(&options);
  RecordingOptionsFromFlags(&options);
  options.Validate();
  const PivotRecordingSource source = RecordingSourceFromFlags();
  const std::optional<OutputRequest> output =
      OutputRequestFromFlags(source.Paths());
  const bool digitizing = !FLAGS_pivots.empty() || !FLAGS_tip.empty();
  if (!FLAGS_report.empty()) {
    if (digitizing) {
      throw InputError(
          "--report is the report of one pivot; --pivots and --tip have "
          "none (use --format=json)");
    }
    // Checked now, as --output is: not an input, not inside a folder read,
    // not the --output file, in a folder that exists.
    OutputRequest report;
    report.path = FLAGS_report;
    report.format = CalibrationFormat::kJson;
    CheckOutputRequest(report, source.Paths());
    std::error_code error;
    if (output &&
        (FLAGS_report == output->path ||
         std::filesystem::equivalent(FLAGS_report, output->path, error))) {
      throw InputError("--report and --output name the same file \"" +
                       FLAGS_report + "\"");
    }
    // The calibration is not worth running when the page cannot be written.
    const std::filesystem::path folder =
        std::filesystem::path(FLAGS_report).parent_path();
    if (!folder.empty() && !std::filesystem::is_directory(folder, error)) {
      throw InputError("--report=" + FLAGS_report + ": no folder \"" +
                       folder.string() + "\"");
    }
  }
  if (digitizing) {
    if (!source.spin.empty()) {
      throw InputError("--spin goes with one pivot, not with --pivots");
    }
    return RunDigitization(options, source, output);
  }
  const PivotRecording recording =
      ReadPivotRecording(source, options.pivot.registration);
  const PivotCalibration calibration = CalibratePivot(recording, options);
  // The JSON holds every frame's residual: built only when it is used.
  const bool want_json = FLAGS_format == "json" ||
                         (output && output->format == CalibrationFormat::kJson);
  const std::string json =
      want_json ? PivotReportJson(recording, calibration) : std::string();
  // Built before any file is written, so that a failure writes none.
  const std::string html = FLAGS_report.empty()
                               ? std::string()
                               : PivotReportHtml(recording, calibration);
  std::cout << (FLAGS_format == "json"
                    ? json
                    : PivotReportText(recording, calibration));
  if (output) {
    // On stderr, so that stdout stays the report (e.g. one JSON object).
    const std::optional<SpinCalibration>& spin = calibration.spin;
    std::cerr << WriteOutput(
        *output, calibration.estimate.pivot.tip,
        calibration.estimate.pivot.rms_mm,
        recording.source + (spin ? "; shaft axis from " + spin->source : ""),
        json, source.Paths(),
        spin ? std::optional<Eigen::Matrix3d>(spin->tip_rotation)
             : std::nullopt);
  }
  if (!FLAGS_report.empty()) {
    WriteCalibrationOutput(FLAGS_report, html, source.Paths());
    std::cerr << "report written to " << FLAGS_report << " (html)\n";
  }
  return 0;
}

}  // namespace
}  // namespace ciscal

int main(int argc, char** argv) {
  return ciscal::AppMain(
      argc, argv,
      "Pivot calibration of a tracked probe: the tip in the probe frame and "
      "the post in the tracker frame, with their uncertainty.\n"
      "Usage: pivot_app --empivot=FILE [--calreadings=FILE --calbody=FILE]\n"
      "       | --optpivot=FILE --calbody=FILE\n"
      "       | --poses=FILE_OR_DIR [--pose_format=" +
          ciscal::PoseFormatNames("|", "") +
          "]\n"
          "         [--transform=NAME]\n"
          "       [--method=robust|horn|ceres|ID] [--model=pose|markers] "
          "[--loss=NAME]\n"
          "       [--loss_scale=auto|MM] [--format=text|json] [--tool=NAME]\n"
          "       [--output=FILE [--output_format=" +
          ciscal::CalibrationFormatNames("|", "") +
          "]\n"
          "        [--from_frame=StylusTip --to_frame=Stylus]] "
          "[--report=FILE.html]\n"
          "       [--spin=FILE_OR_DIR [--min_spin_deg=30]] (with --poses: the "
          "shaft axis, and --output writes the full tool-tip frame)\n"
          "       --poses=...|--empivot=... --pivots=auto|N [--tip=x,y,z]\n"
          "         [--model=pose|markers] [--frame_rate_hz=20]",
      ciscal::Run);
}
