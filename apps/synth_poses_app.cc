// synth_poses_app: writes one synthetic pivot recording as tracker software
// would: 4x4 matrices (a file and a scikit-surgery style folder), a PLUS
// sequence header and an NDI-style CSV.

#include <gflags/gflags.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>

#include "apps/app_main.h"
#include "ciscal/core/error.h"
#include "ciscal/core/output_files.h"
#include "ciscal/core/pose_io.h"
#include "ciscal/sim/synthetic.h"
#include "ciscal/sim/synthetic_spin.h"
#include "ciscal/solvers/pivot_algebraic.h"
#include "ciscal/solvers/registration.h"

DEFINE_string(out_dir, "", "Folder to write the recordings into.");
DEFINE_uint64(seed, 1, "Seed of the random generator (std::mt19937_64).");
DEFINE_int32(frames, 20, "Number of frames recorded.");
DEFINE_int32(missing, 2,
             "Frames the tracker lost (written as missing where the format "
             "can say so, left out of the matrices).");
DEFINE_double(noise, 0.25, "Marker noise, standard deviation in mm.");
DEFINE_double(pivot_angle_deg, 30.0,
              "Pivot tilt and spin, uniform in +- this many degrees.");
DEFINE_int32(spin_frames, 0,
             "Also write a spin recording of the same tool with this many "
             "frames (spin-matrices.txt, spin.igs.mha): twisted 180 degrees "
             "about its shaft and back, the shaft wobbling 0.5 degrees, pose "
             "noise 0.1 degrees and 0.1 mm (sim/synthetic_spin.h); 0: none.");

namespace ciscal {
namespace {

int Run(const std::vector<std::string>& args) {
  if (!args.empty() || FLAGS_out_dir.empty()) {
    throw InputError("usage: synth_poses_app --out_dir=DIR [flags]");
  }
  // It writes one file per frame into a folder, and the matrices file of
  // 10^6 frames is about 170 MB, near the 256 MiB the readers take: more is
  // refused before anything is generated (2*10^9 frames ran to 7.8 GB).
  constexpr int kMaxFrames = 1000000;
  if (FLAGS_frames < 3 || FLAGS_frames > kMaxFrames || FLAGS_missing < 0 ||
      FLAGS_missing > FLAGS_frames - 3) {
    throw InputError("--frames must be between 3 and " +
                     std::to_string(kMaxFrames) + " (got " +
                     std::to_string(FLAGS_frames) +
                     ") and --missing in [0, frames - 3]");
  }
  CheckFlagRange("noise", FLAGS_noise, 0.0, 1000.0);
  CheckFlagRange("pivot_angle_deg", FLAGS_pivot_angle_deg, 0.0, 180.0);
  CheckFlagRange("spin_frames", FLAGS_spin_frames, 0, kMaxFrames);
  CreateFolders(FLAGS_out_dir);
  Rng rng(FLAGS_seed);
  PivotScenario scenario;
  scenario.num_frames = FLAGS_frames;
  scenario.noise_sigma_mm = FLAGS_noise;
  scenario.pivot_angle_deg = FLAGS_pivot_angle_deg;
  const PivotRecording truth = GeneratePivotRecording(scenario, &rng);
  // Poses as a tracker measures them: its tool definition (the true marker
  // geometry) registered to the noisy markers, with the fit's RMS residual
  // as the tracking error, as NDI reports it.
  std::vector<int> order(FLAGS_frames);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<int> lost(order.begin(), order.begin() + FLAGS_missing);
  std::sort(lost.begin(), lost.end());

  PoseRecording recording;
  for (int k = 0; k < FLAGS_frames; ++k) {
    if (std::binary_search(lost.begin(), lost.end(), k)) {
      recording.skipped.push_back({k, "State Missing"});
      continue;
    }
    const Rigid3 pose =
        Register(RegistrationMethod::kHorn, truth.geometry, truth.frames[k]);
    const PointErrors fit = ComparePoints(
        truth.geometry.Transformed(pose).points(), truth.frames[k].points());
    recording.poses.push_back(pose);
    recording.frame_indices.push_back(k);
    recording.tracking_error_mm.push_back(fit.rms);
  }
  const std::string root = FLAGS_out_dir + "/pivot";
  // All four or none (a failure midway left a partial set behind).
  std::vector<std::pair<std::string, std::string>> matrices;
  for (size_t i = 0; i < recording.poses.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "%04d.txt", recording.frame_indices[i]);
    matrices.emplace_back(
        name, PoseMatricesText(MakePoseRecording({recording.poses[i]})));
  }
  OutputFiles out;
  out.Add(root + "-matrices.txt", PoseMatricesText(recording));
  out.AddFolder(root + "-matrices", matrices);
  out.Add(root + ".igs.mha", PlusSequenceText(recording, "StylusToReference"));
  out.Add(root + ".csv", PoseCsvText(recording));
  // Drawn after the pivot recording, which stays the same with or without.
  SpinRecording spin;
  if (FLAGS_spin_frames > 0) {
    SpinScenario spin_scenario;
    spin_scenario.num_frames = FLAGS_spin_frames;
    spin_scenario.tip_mm = truth.tip;
    spin = GenerateSpinRecording(spin_scenario, &rng);
    const PoseRecording spin_recording = MakePoseRecording(spin.poses);
    out.Add(FLAGS_out_dir + "/spin-matrices.txt",
            PoseMatricesText(spin_recording));
    out.Add(FLAGS_out_dir + "/spin.igs.mha",
            PlusSequenceText(spin_recording, "StylusToReference"));
  }
  out.Commit();

  const PivotResult result = SolvePivotAlgebraic(recording.poses);
  std::printf(
      "wrote %s-matrices.txt, %s-matrices/, %s.igs.mha, %s.csv (seed %llu)\n"
      "true post %.4f %.4f %.4f, tip %.4f %.4f %.4f; algebraic post %.4f %.4f "
      "%.4f, tip %.4f "
      "%.4f %.4f, rms %.4f mm, %zu frames kept\n",
      root.c_str(), root.c_str(), root.c_str(), root.c_str(),
      static_cast<unsigned long long>(FLAGS_seed), truth.post.x(),
      truth.post.y(), truth.post.z(), truth.tip.x(), truth.tip.y(),
      truth.tip.z(), result.post.x(), result.post.y(), result.post.z(),
      result.tip.x(), result.tip.y(), result.tip.z(), result.rms_mm,
      recording.poses.size());
  if (FLAGS_spin_frames > 0) {
    std::printf(
        "wrote %s/spin-matrices.txt, %s/spin.igs.mha: %d frames, true shaft "
        "axis %.6f %.6f %.6f (tool frame, tip toward the markers)\n",
        FLAGS_out_dir.c_str(), FLAGS_out_dir.c_str(), FLAGS_spin_frames,
        spin.shaft_axis.x(), spin.shaft_axis.y(), spin.shaft_axis.z());
  }
  return 0;
}

}  // namespace
}  // namespace ciscal

int main(int argc, char** argv) {
  return ciscal::AppMain(
      argc, argv,
      "Writes one synthetic pivot recording (known truth) as 4x4 matrices, a "
      "folder of matrices, a PLUS sequence header and an NDI-style CSV.\n"
      "Usage: synth_poses_app --out_dir=DIR [--seed=N] [--frames=N] "
      "[--missing=N] [--noise=MM] [--spin_frames=N]",
      ciscal::Run);
}
