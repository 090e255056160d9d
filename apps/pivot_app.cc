// pivot_app: pivot calibration of one tracked probe, closed form or refined
// with Ceres, with its uncertainty and a quality report.

#include <gflags/gflags.h>

#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "apps/app_main.h"
#include "apps/digitization_report.h"
#include "apps/pivot_export.h"
#include "apps/pivot_input.h"
#include "apps/pivot_report.h"
#include "apps/pivot_spin.h"
#include "ciscal/core/error.h"
#include "ciscal/core/text_reader.h"
#include "ciscal/solvers/landmark_digitization.h"

// apps/pivot_input.cc: the recordings read (never overwritten by --output).
DECLARE_string(poses);
DECLARE_string(empivot);
DECLARE_string(optpivot);
DECLARE_string(calbody);
DECLARE_string(calreadings);

DEFINE_string(method, "robust",
              "robust: consensus over frames, then the --model below with "
              "the robust --loss at a scale from the data; horn: the closed "
              "form (per-frame registration by --registration, algebraic "
              "pivot); ceres: refines the closed form with the --model "
              "below; or any method id of compare_app's list "
              "(solvers/pivot_methods.cc).");
DEFINE_string(model, "",
              "Model of --method=robust and ceres, and of --pivots: pose "
              "(sum_k rho(|F_k tip - post|^2) over the per-frame poses) or "
              "markers (joint maximum likelihood over the raw markers). "
              "Default: markers for marker recordings, pose for --poses "
              "(and for --pivots with --tip).");
DEFINE_string(format, "text", "Output: text (for people) or json.");
DEFINE_string(pivots, "",
              "A landmark-digitizing recording (--poses, --empivot, "
              "--optpivot) that pivots on "
              "several points in turn: auto finds the pivot episodes and "
              "posts and solves one tip and all posts jointly; N requires N "
              "posts (solvers/landmark_digitization.h).");
DEFINE_string(tip, "",
              "x,y,z: the tip (tool frame, mm) already known; with it the "
              "posts of a --pivots recording are just digitized.");
DEFINE_double(frame_rate_hz, 20.0,
              "--pivots: the recording's frame rate (poses carry no time).");
DEFINE_double(pivot_gate_mm, 1.5,
              "--pivots: the tip stays within max(this, the 99.9% radius of "
              "its noise) of a point during an episode (PLUS: 1.5 mm).");
DEFINE_double(min_shaft_motion_mm, 30.0,
              "--pivots: the tool origin moves at least this far during an "
              "episode of at least 1 s (PLUS: 30 mm).");

namespace ciscal {
namespace {

// --method=robust|horn|ceres [--model=...] as documented, or a registry id.
const PivotMethodInfo& MethodFromFlags() {
  if (FLAGS_method == "horn") return FindPivotMethod("algebraic");
  if (FLAGS_method != "ceres" && FLAGS_method != "robust") {
    std::string valid = "robust, horn, ceres";
    for (const PivotMethodInfo& method : PivotMethods()) {
      if (FLAGS_method == method.id) {
        if (!FLAGS_model.empty()) {
          throw InputError("--model goes with --method=robust or ceres");
        }
        return method;
      }
      valid += std::string(", ") + method.id;
    }
    throw InputError("unknown --method \"" + FLAGS_method +
                     "\"; valid: " + valid);
  }
  const std::string model = !FLAGS_model.empty()
                                ? FLAGS_model
                                : (FLAGS_poses.empty() ? "markers" : "pose");
  if (model != "pose" && model != "markers") {
    throw InputError("unknown --model \"" + model + "\"; valid: pose, markers");
  }
  return FindPivotMethod(FLAGS_method == "robust" ? "robust_" + model : model);
}

// --pivots=auto|N and --tip=x,y,z into the digitization's options, the
// loss from the shared flags.
DigitizationOptions DigitizationOptionsFromFlags(
    const PivotCalibrationOptions& calibration) {
  if (FLAGS_method != "robust") {
    throw InputError(
        "--pivots runs the robust pose model (--model=pose) or marker model "
        "(--model=markers); it takes no --method");
  }
  DigitizationOptions options;
  // The single pivot's default: markers for marker recordings; a known tip
  // goes with the pose model.
  options.model = !FLAGS_model.empty()
                      ? ParseDigitizationModel(FLAGS_model)
                      : (FLAGS_poses.empty() && FLAGS_tip.empty()
                             ? DigitizationModel::kMarkers
                             : DigitizationModel::kPose);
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
  options.solve.loss = calibration.refine.loss;
  options.solve.auto_scale = calibration.robust.auto_scale;
  options.solve.tracker = calibration.tracker;
  options.Validate();
  return options;
}

// pivot_app --pivots: one tip and every post of a digitizing recording.
int RunDigitization(const PivotCalibrationOptions& calibration,
                    const std::optional<OutputRequest>& output,
                    const std::vector<std::string>& inputs) {
  const DigitizationOptions options = DigitizationOptionsFromFlags(calibration);
  const bool markers = options.model == DigitizationModel::kMarkers;
  const PivotInput input =
      DigitizationInput(PivotInputFromFlags(calibration.registration), markers,
                        calibration.registration);
  const LandmarkDigitization result = DigitizeLandmarks(
      input.poses, options, markers ? input.frames : std::vector<PointCloud>());
  const std::string json = DigitizationReportJson(input, options, result);
  std::cout << (FLAGS_format == "json"
                    ? json
                    : DigitizationReportText(input, options, result));
  if (output) {
    std::cerr << WriteOutput(*output, result.estimate.tip,
                             DigitizationRmsMm(input, result), input.source,
                             json, inputs);
  }
  return 0;
}

int Run(const std::vector<std::string>& args) {
  CheckReportCommandLine(args, FLAGS_format);
  const PivotRun run{&MethodFromFlags(), CalibrationOptionsFromFlags()};
  run.options.Validate();
  std::vector<std::string> inputs;
  for (const std::string* flag : {&FLAGS_poses, &FLAGS_empivot, &FLAGS_optpivot,
                                  &FLAGS_calbody, &FLAGS_calreadings}) {
    if (!flag->empty()) inputs.push_back(*flag);
  }
  for (const std::string& spin : SpinInputs()) inputs.push_back(spin);
  const std::optional<OutputRequest> output = OutputRequestFromFlags(inputs);
  if (!FLAGS_pivots.empty() || !FLAGS_tip.empty()) {
    if (!SpinInputs().empty()) {
      throw InputError("--spin goes with one pivot, not with --pivots");
    }
    return RunDigitization(run.options, output, inputs);
  }
  const PivotInput input = PivotInputFromFlags(run.options.registration);
  const PivotEstimate estimate =
      EstimatePivotFromInput(input, *run.method, run.options);
  const std::optional<SpinCalibration> spin =
      SpinCalibrationFromFlags(input, estimate.pivot.tip);
  // The JSON holds every frame's residual: built only when it is used.
  const bool want_json = FLAGS_format == "json" ||
                         (output && output->format == CalibrationFormat::kJson);
  std::vector<JsonField> extra;
  if (spin) extra.push_back(SpinReportJson(*spin));
  const std::string json =
      want_json ? PivotReportJson(input, run, estimate, extra) : std::string();
  std::cout << (FLAGS_format == "json"
                    ? json
                    : PivotReportText(input, run, estimate) +
                          (spin ? SpinReportText(*spin) : std::string()));
  if (output) {
    // On stderr, so that stdout stays the report (e.g. one JSON object).
    std::cerr << WriteOutput(
        *output, estimate.pivot.tip, estimate.pivot.rms_mm,
        input.source + (spin ? "; shaft axis from " + spin->source : ""), json,
        inputs,
        spin ? std::optional<Eigen::Matrix3d>(spin->tip_rotation)
             : std::nullopt);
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
      "       | --poses=FILE_OR_DIR [--pose_format=auto|matrices|plus|csv]\n"
      "         [--transform=NAME]\n"
      "       [--method=robust|horn|ceres|ID] [--model=pose|markers] "
      "[--loss=NAME]\n"
      "       [--loss_scale=auto|MM] [--format=text|json] [--tool=NAME]\n"
      "       [--output=FILE [--output_format=plus-xml|itk-tfm|matrix|json]\n"
      "        [--from_frame=StylusTip --to_frame=Stylus]]\n"
      "       [--spin=FILE_OR_DIR [--min_spin_deg=30]] (with --poses: the "
      "shaft axis, and --output writes the full tool-tip frame)\n"
      "       --poses=...|--empivot=... --pivots=auto|N [--tip=x,y,z]\n"
      "         [--model=pose|markers] [--frame_rate_hz=20]",
      ciscal::Run);
}
