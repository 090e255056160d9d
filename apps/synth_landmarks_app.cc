// synth_landmarks_app: writes a synthetic landmark registration with known
// truth, the input of register_app.

#include <gflags/gflags.h>

#include <filesystem>
#include <iostream>

#include "apps/app_main.h"
#include "ciscal/core/calibration_writers.h"
#include "ciscal/core/error.h"
#include "ciscal/core/file_util.h"
#include "ciscal/core/point_list_io.h"
#include "ciscal/core/string_util.h"
#include "ciscal/sim/synthetic_landmarks.h"

DEFINE_string(out_dir, "", "Folder to write the files into.");
DEFINE_uint64(seed, 1, "Seed of the random generator (std::mt19937_64).");
DEFINE_int32(landmarks, 8, "Number of landmarks (3 to 1000).");
DEFINE_int32(slip_landmark, 0,
             "Landmark (1-based) digitized --slip_mm off; 0: none.");
DEFINE_double(slip_mm, 4.0, "Size of the slip of --slip_landmark.");

namespace ciscal {
namespace {

int Run(const std::vector<std::string>& args) {
  if (!args.empty() || FLAGS_out_dir.empty()) {
    throw InputError("usage: synth_landmarks_app --out_dir=DIR [--seed=N]");
  }
  if (FLAGS_landmarks < 3 || FLAGS_landmarks > 1000 ||
      FLAGS_slip_landmark < 0 || FLAGS_slip_landmark > FLAGS_landmarks) {
    throw InputError(
        "--landmarks must be 3 to 1000 and --slip_landmark 0 to it");
  }
  CheckFlagRange("slip_mm", FLAGS_slip_mm, 0.0, 1000.0);
  LandmarkScenario scenario;
  scenario.num_landmarks = FLAGS_landmarks;
  scenario.slip_landmark = FLAGS_slip_landmark - 1;
  scenario.slip_mm = FLAGS_slip_mm;
  Rng rng(FLAGS_seed);
  const LandmarkProblem problem = GenerateLandmarkProblem(scenario, &rng);

  std::filesystem::create_directories(FLAGS_out_dir);
  const std::string dir = FLAGS_out_dir + "/";
  PointList moving;
  moving.points = problem.moving;
  moving.labels = problem.labels;
  WriteFileAtomically(dir + "tracker.csv",
                      FormatPointList(PointListFormat::kCsv, moving));
  PointList fixed;
  fixed.points = problem.fixed;
  fixed.labels = problem.labels;
  WriteFileAtomically(
      dir + "model.mrk.json",
      FormatPointList(PointListFormat::kSlicerMarkupsJson, fixed));
  PointList targets;
  targets.points = problem.targets;
  targets.labels = problem.target_labels;
  WriteFileAtomically(dir + "targets.csv",
                      FormatPointList(PointListFormat::kCsv, targets));
  // The targets' true positions in the tracker: register_app maps them with
  // --targets_frame=moving, and their distance from targets.csv is the TRE.
  targets.points =
      problem.targets.Transformed(problem.moving_to_fixed.inverse());
  WriteFileAtomically(dir + "targets_tracker.csv",
                      FormatPointList(PointListFormat::kCsv, targets));
  std::string fle =
      "# label, sigma x, y, z (mm, model frame): model and "
      "digitizer errors together\n";
  for (size_t i = 0; i < problem.labels.size(); ++i) {
    const Vec3 s = problem.covariances[i].diagonal().cwiseSqrt();
    fle += StringPrintf("%s,%.6g,%.6g,%.6g\n", problem.labels[i].c_str(), s.x(),
                        s.y(), s.z());
  }
  WriteFileAtomically(dir + "fle.csv", fle);
  RegistrationTransform truth;
  truth.moving_to_fixed = problem.moving_to_fixed;
  truth.source =
      "the truth of synth_landmarks_app --seed=" + std::to_string(FLAGS_seed);
  WriteFileAtomically(dir + "truth.txt",
                      FormatRegistration(CalibrationFormat::kMatrix, truth));
  std::cout << "wrote tracker.csv, model.mrk.json, targets.csv, "
               "targets_tracker.csv, fle.csv, truth.txt to "
            << FLAGS_out_dir << " (seed " << FLAGS_seed << ")\n";
  return 0;
}

}  // namespace
}  // namespace ciscal

int main(int argc, char** argv) {
  return ciscal::AppMain(
      argc, argv,
      "Writes a synthetic landmark registration with known truth.\n"
      "Usage: synth_landmarks_app --out_dir=DIR [--seed=N] [--landmarks=8] "
      "[--slip_landmark=K --slip_mm=4]",
      ciscal::Run);
}
