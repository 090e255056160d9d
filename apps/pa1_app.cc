// pa1_app: the PA1 pipeline on one data set (distortion calibration, EM and
// optical pivot calibration), written in the course's output1 format.

#include <gflags/gflags.h>

#include <cstdio>
#include <ctime>
#include <iostream>

#include "apps/app_main.h"
#include "apps/course_report.h"
#include "ciscal/core/error.h"
#include "ciscal/core/file_util.h"
#include "ciscal/core/output_files.h"
#include "ciscal/core/pa1_io.h"
#include "ciscal/core/text_reader.h"
#include "ciscal/pa1/pa1_pipeline.h"

DEFINE_string(output_dir, "OUTPUT",
              "Folder for <name>-output1.txt; created if missing.");
DEFINE_string(registration, "horn",
              "Point-set registration used throughout: horn (unit "
              "quaternions) or svd (Arun/Umeyama).");
DEFINE_double(min_rotation_deg, 15.0,
              "Smallest rotation spread (largest angle between two frames' "
              "orientations) a pivot recording must show.");

DEFINE_bool(correct_distortion, false,
            "Fit an EM distortion correction (Bernstein polynomial, degree "
            "and ridge by leave-one-frame-out cross-validation) to the "
            "calibration frames, correct the EM pivot markers with it and "
            "write the corrected EM post.");
DEFINE_int32(distortion_max_degree, 5,
             "Highest polynomial degree (1..8) tried by "
             "--correct_distortion.");

namespace ciscal {
namespace {

void PrintPost(const char* label, const PivotResult& pivot) {
  std::printf(
      "%-13s post %9.3f %9.3f %9.3f   residual RMS %.3f mm, "
      "rotation spread %.1f deg\n",
      label, pivot.post.x(), pivot.post.y(), pivot.post.z(), pivot.rms_mm,
      pivot.rotation_spread_deg);
}

int Run(const std::vector<std::string>& args) {
  if (args.size() != 1) {
    throw InputError(
        "expected one file root, e.g. pa1_app data/synth-a "
        "(see --help)");
  }
  Pa1Options options;
  options.registration = ParseRegistrationMethod(FLAGS_registration);
  options.pivot.min_rotation_deg = FLAGS_min_rotation_deg;
  if (FLAGS_correct_distortion) {
    options.distortion.emplace();
    options.distortion->max_degree = FLAGS_distortion_max_degree;
  }
  // Before any file is read, so that a bad flag is reported first.
  options.Validate();
  const std::clock_t start = std::clock();
  const std::string& root = args[0];
  // Every input, the optional ones too, is read before anything is written,
  // so that a bad file leaves no output behind.
  const Pa1Input input = ReadPa1Input(root);
  const std::string expected_path = root + "-output1.txt";
  const bool has_expected = FileExists(expected_path);
  const Output1 expected =
      has_expected ? ReadOutput1(expected_path) : Output1{};
  const std::string auxiliary_path = root + "-auxilliary1.txt";
  // Its posts are all optional: none when there is no file.
  const Auxiliary truth =
      FileExists(auxiliary_path) ? ReadAuxiliary(auxiliary_path) : Auxiliary{};
  const std::string out_path =
      FLAGS_output_dir + "/" + BaseName(root) + "-output1.txt";
  CheckNotACourseFile(out_path, root);
  const Pa1Result result = RunPa1(input, options);

  CreateFolders(FLAGS_output_dir);
  WriteOutput1(out_path, result.output);
  const double cpu_ms = 1000.0 * (std::clock() - start) / CLOCKS_PER_SEC;

  std::printf("%s -> %s (registration %s, %.1f ms CPU)\n", root.c_str(),
              out_path.c_str(), FLAGS_registration.c_str(), cpu_ms);
  PrintPost("EM probe", result.em_pivot);
  if (result.corrected_em_pivot) {
    PrintPost("EM corrected", *result.corrected_em_pivot);
  }
  PrintPost("Optical probe", result.opt_pivot);
  if (result.distortion) {
    const CorrectedFrames& corrected = result.distortion->empivot;
    std::fputs(DescribeDistortionFit(result.distortion->fit).c_str(), stdout);
    std::printf(
        "  EM pivot markers outside the calibration volume: %d of %d, up to "
        "%.1f mm\n",
        corrected.num_outside, corrected.num_points, corrected.max_outside_mm);
  }
  if (has_expected) PrintOutput1Comparison(result.output, expected);
  if (truth.em_post_actual) {
    std::printf("  EM post       vs true post %.4f mm\n",
                (result.em_pivot.post - *truth.em_post_actual).norm());
    if (result.corrected_em_pivot) {
      std::printf("  EM corrected  vs true post %.4f mm\n",
                  (result.output.em_post - *truth.em_post_actual).norm());
    }
  }
  if (truth.opt_post_actual) {
    std::printf("  optical post  vs true post %.4f mm\n",
                (result.output.opt_post - *truth.opt_post_actual).norm());
  }
  return 0;
}

}  // namespace
}  // namespace ciscal

int main(int argc, char** argv) {
  return ciscal::AppMain(
      argc, argv,
      "Runs the PA1 pipeline on one data set.\n"
      "Usage: pa1_app <fileroot> [--output_dir=DIR] [--registration=horn|svd] "
      "[--correct_distortion]\n"
      "Reads <fileroot>-calbody.txt, -calreadings.txt, -empivot.txt and "
      "-optpivot.txt, writes DIR/<name>-output1.txt (EM post, optical post in "
      "EM base coordinates, C_expected per frame) and, when "
      "<fileroot>-output1.txt exists, prints the errors against it.",
      ciscal::Run);
}
