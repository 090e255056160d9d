// pa2_app: the PA2 pipeline on one data set (distortion correction on the
// calibration frames, EM pivot, EM -> CT registration through the fiducials,
// navigation in CT) with the error budget of every navigation point.

#include <gflags/gflags.h>

#include <cstdio>
#include <ctime>

#include "apps/app_main.h"
#include "apps/course_report.h"
#include "apps/pa2_report.h"
#include "apps/pivot_flags.h"
#include "ciscal/core/error.h"
#include "ciscal/core/output_files.h"
#include "ciscal/core/pa2_io.h"
#include "ciscal/pa2/pa2_error_budget.h"
#include "ciscal/pa2/pa2_pipeline.h"

DEFINE_string(output_dir, "OUTPUT",
              "Folder for <name>-output1.txt, <name>-output2.txt and "
              "<name>-report.json; created if missing.");
DEFINE_string(pivot_method, "markers",
              "EM pivot calibration on the corrected markers, a method of the "
              "registry (algebraic, averaged, sphere, pose, markers, ...); "
              "markers, the Ceres joint marker model, also estimates the "
              "probe's marker geometry from all pivot frames.");
DEFINE_bool(correct_distortion, true,
            "Fit an EM distortion correction (Bernstein polynomial, degree "
            "and ridge by cross-validation over the calibration frames) and "
            "correct every EM measurement with it.");
DEFINE_int32(distortion_max_degree, 6,
             "Highest polynomial degree (1..8) the cross-validation tries.");
DEFINE_string(distortion_model, "both",
              "Which distortion model the cross-validation may choose: "
              "correction (true = x + d(x), the course's), field (measured = "
              "x + d(x), inverted) or both.");
DEFINE_int32(budget_trials, 200,
             "Monte Carlo trials per error source for the error budget.");
// --seed (apps/calibration_flags.cc) also seeds the error budget's Monte Carlo.
DECLARE_uint64(seed);

namespace ciscal {
namespace {

int Run(const std::vector<std::string>& args) {
  if (args.size() != 1) {
    throw InputError(
        "expected one file root, e.g. pa2_app ../shared/data/pa2/pa2-debug-a "
        "(see --help)");
  }
  Pa2Options options;
  const CalibrationOptions calibration = CalibrationOptionsFromFlags();
  calibration.Validate();
  options.calibration = MethodOptions(calibration, /*pose_recording=*/false);
  options.pivot_method = FLAGS_pivot_method;
  if (FLAGS_correct_distortion) {
    options.distortion->max_degree = FLAGS_distortion_max_degree;
    if (FLAGS_distortion_model == "correction") {
      options.distortion->directions = {DistortionDirection::kCorrection};
    } else if (FLAGS_distortion_model == "field") {
      options.distortion->directions = {DistortionDirection::kField};
    } else if (FLAGS_distortion_model != "both") {
      throw InputError(
          "--distortion_model must be correction, field or "
          "both, got '" +
          FLAGS_distortion_model + "'");
    }
  } else {
    options.distortion.reset();
  }
  options.Validate();
  ErrorBudgetOptions budget_options;
  budget_options.trials = FLAGS_budget_trials;
  budget_options.seed = FLAGS_seed;
  budget_options.Validate();

  const std::clock_t start = std::clock();
  const std::string& root = args[0];
  // Every input, the optional ones too, is read before anything is written.
  const Pa2Input input = ReadPa2Input(root);
  const Pa2References references = ReadPa2References(input, root);

  const std::string out_root = FLAGS_output_dir + "/" + BaseName(root);
  const std::string output1_path = out_root + "-output1.txt";
  const std::string output2_path = out_root + "-output2.txt";
  const std::string report_path = out_root + "-report.json";
  for (const std::string& path : {output1_path, output2_path, report_path}) {
    CheckNotACourseFile(path, root);
  }

  const Pa2Result result = RunPa2(input, options);
  const ErrorBudget budget =
      PredictNavigationError(input, options, result, budget_options);

  CreateFolders(FLAGS_output_dir);
  const Pa2Run run{root, input.pa1.empivot.frames.size(), options,
                   budget_options};
  WriteFilesTogether(
      {{output1_path, Output1Text(output1_path, result.output1)},
       {output2_path, Output2Text(output2_path, result.navigation.tips_in_ct)},
       {report_path, Pa2ReportJson(run, result, budget, references)}});
  const double cpu_ms = 1000.0 * (std::clock() - start) / CLOCKS_PER_SEC;

  std::printf("%s -> %s, %s, %s (%.0f ms CPU)\n", root.c_str(),
              output1_path.c_str(), output2_path.c_str(), report_path.c_str(),
              cpu_ms);
  std::fputs(Pa2ReportText(run, result, budget, references).c_str(), stdout);
  if (references.output1) {
    PrintOutput1Comparison(result.output1, *references.output1);
  }
  return 0;
}

}  // namespace
}  // namespace ciscal

int main(int argc, char** argv) {
  return ciscal::AppMain(
      argc, argv,
      "Runs the PA2 pipeline on one data set.\n"
      "Usage: pa2_app <fileroot> [--output_dir=DIR] [--registration=horn|svd] "
      "[--pivot_method=ID] [--loss=NAME] "
      "[--correct_distortion=true|false] [--distortion_max_degree=6] "
      "[--distortion_model=both|correction|field] "
      "[--budget_trials=200] [--seed=1]\n"
      "Reads <fileroot>-calbody.txt, -calreadings.txt, -empivot.txt, "
      "-optpivot.txt, -ct-fiducials.txt, -em-fiducialss.txt and -EM-nav.txt; "
      "writes DIR/<name>-output1.txt, DIR/<name>-output2.txt (the probe tip "
      "in CT per navigation frame) and DIR/<name>-report.json (the error "
      "budget), all or none. Where <fileroot>-output1.txt, -output2.txt and "
      "-auxilliary2.txt exist it prints the errors against them.",
      ciscal::Run);
}
