// synth_poses_app: writes one synthetic pivot recording as tracker software
// would: 4x4 matrices (a file and a scikit-surgery style folder), a PLUS
// sequence header and an NDI-style CSV. With --posts=N, a landmark-digitizing
// session on N posts instead (ciscal/sim/synthetic_multi_pivot.h), with its
// truth.

#include <gflags/gflags.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>

#include "apps/app_main.h"
#include "ciscal/core/course_io.h"
#include "ciscal/core/error.h"
#include "ciscal/core/json_util.h"
#include "ciscal/core/output_files.h"
#include "ciscal/core/pose_io.h"
#include "ciscal/core/string_util.h"
#include "ciscal/sim/synthetic.h"
#include "ciscal/sim/synthetic_multi_pivot.h"
#include "ciscal/sim/synthetic_spin.h"
#include "ciscal/solvers/pivot/pivot_algebraic.h"
#include "ciscal/solvers/registration/registration.h"

DEFINE_string(out_dir, "", "Folder to write the recordings into.");
DEFINE_uint64(seed, 1, "Seed of the random generator (std::mt19937_64).");
DEFINE_int32(frames, 20, "Number of frames recorded.");
DEFINE_int32(missing, 2,
             "Frames the tracker lost (written as missing where the format "
             "can say so, left out of the matrices).");
DEFINE_double(noise, 0.25, "Marker noise, standard deviation in mm.");
DEFINE_double(pivot_angle_deg, 30.0,
              "Pivot tilt and spin, uniform in +- this many degrees.");
DEFINE_int32(
    posts, 0,
    "0: one pivot recording (--frames, --pivot_angle_deg); N: a "
    "landmark-digitizing session pivoting on N posts in turn, with "
    "transits, still moments and short slips "
    "(ciscal/sim/synthetic_multi_pivot.h), its truth in pivot-truth.json, "
    "the posts in a model frame (turned 30 degrees about z, moved "
    "by 10, -20, 1500 mm) in pivot-model.csv, their centroid in "
    "pivot-targets.csv and the measured markers of every frame in "
    "pivot-empivot.txt (PA1 empivot format).");
DEFINE_bool(revisit, false, "--posts: the last episode revisits post 0.");
DEFINE_double(slipped_fraction, 0.0,
              "--posts: share of the pivoting frames slipped, in runs.");
DEFINE_double(rate_hz, 0.0,
              "--posts: frame rate (0: uniform in 20-60 Hz, drawn).");
DEFINE_double(orientation_error_deg, 0.1,
              "--posts: AR(1) orientation error of the markers, degrees.");
DEFINE_int32(
    spin_frames, 0,
    "Also write a spin recording of the same tool with this many "
    "frames (spin-matrices.txt, spin.igs.mha): twisted 180 degrees "
    "about its shaft and back, the shaft wobbling 0.5 degrees, pose "
    "noise 0.1 degrees and 0.1 mm (ciscal/sim/synthetic_spin.h); 0: none.");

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
  CheckFlagRange("slipped_fraction", FLAGS_slipped_fraction, 0.0, 0.4);
  CheckFlagRange("rate_hz", FLAGS_rate_hz, 0.0, 1000.0);
  CheckFlagRange("orientation_error_deg", FLAGS_orientation_error_deg, 0.0,
                 10.0);
  if (FLAGS_posts < 0 || FLAGS_posts > 100) {
    throw InputError("--posts must be between 0 and 100, got " +
                     std::to_string(FLAGS_posts));
  }
  CheckFlagRange("spin_frames", FLAGS_spin_frames, 0, kMaxFrames);
  CreateFolders(FLAGS_out_dir);
  Rng rng(FLAGS_seed);
  PointCloud geometry;
  Vec3 tip = Vec3::Zero();
  std::vector<PointCloud> frames;
  std::string summary, truth_json, model_csv, targets_csv;
  if (FLAGS_posts == 0) {
    PivotScenario scenario;
    scenario.num_frames = FLAGS_frames;
    scenario.noise_sigma_mm = FLAGS_noise;
    scenario.pivot_angle_deg = FLAGS_pivot_angle_deg;
    const SyntheticPivot truth = GeneratePivotRecording(scenario, &rng);
    geometry = truth.geometry;
    frames = truth.frames;
    tip = truth.tip;
    summary = StringPrintf("true post %.4f %.4f %.4f, tip %.4f %.4f %.4f; ",
                           truth.post.x(), truth.post.y(), truth.post.z(),
                           truth.tip.x(), truth.tip.y(), truth.tip.z());
  } else {
    MultiPivotScenario scenario;
    scenario.num_posts = FLAGS_posts;
    scenario.revisit_first = FLAGS_revisit;
    scenario.slipped_fraction = FLAGS_slipped_fraction;
    scenario.noise_sigma_mm = FLAGS_noise;
    scenario.orientation_error_deg = FLAGS_orientation_error_deg;
    if (FLAGS_rate_hz > 0.0) {
      scenario.rate_min_hz = scenario.rate_max_hz = FLAGS_rate_hz;
    }
    const MultiPivotRecording truth =
        GenerateMultiPivotRecording(scenario, &rng);
    geometry = truth.geometry;
    frames = truth.frames;
    tip = truth.tip;
    std::vector<std::string> posts, episodes;
    for (const Vec3& post : truth.posts) posts.push_back(JsonArray(post));
    // The landmarks as a model (an image, a plan) has them: the posts in a
    // frame turned 30 degrees about z and moved, labelled L-1, L-2, ...;
    // and one target, their centroid, for register_app's predicted TRE.
    const Rigid3 tracker_to_model = MakeRigid(
        Eigen::AngleAxisd(0.5235987755982988, Vec3::UnitZ()).toRotationMatrix(),
        Vec3(10.0, -20.0, 1500.0));
    Vec3 centroid = Vec3::Zero();
    for (size_t p = 0; p < truth.posts.size(); ++p) {
      const Vec3 m = tracker_to_model * truth.posts[p];
      model_csv +=
          StringPrintf("L-%zu,%.6f,%.6f,%.6f\n", p + 1, m.x(), m.y(), m.z());
      centroid += m / truth.posts.size();
    }
    targets_csv = StringPrintf("T-1,%.6f,%.6f,%.6f\n", centroid.x(),
                               centroid.y(), centroid.z());
    for (const MultiPivotEpisodeTruth& e : truth.episodes) {
      episodes.push_back(StringPrintf("{\"post\": %d, \"frames\": [%d, %d]}",
                                      e.post, e.first_frame, e.last_frame));
    }
    truth_json = "{\n  \"seed\": " + std::to_string(FLAGS_seed) +
                 ",\n  \"rate_hz\": " + JsonNumber(truth.rate_hz) +
                 ",\n  \"tip\": " + JsonArray(truth.tip) + ",\n  \"posts\": [" +
                 Join(posts) + "],\n  \"episodes\": [" + Join(episodes) +
                 "]\n}\n";
    summary = StringPrintf("%d posts, %zu episodes, %zu frames at %.1f Hz; ",
                           FLAGS_posts, truth.episodes.size(), frames.size(),
                           truth.rate_hz);
  }
  const int num_frames = static_cast<int>(frames.size());
  if (FLAGS_missing > num_frames - 3) {
    throw InputError("--missing must be at most frames - 3");
  }
  // Poses as a tracker measures them: its tool definition (the true marker
  // geometry) registered to the noisy markers, with the fit's RMS residual
  // as the tracking error, as NDI reports it.
  std::vector<int> order(num_frames);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<int> lost(order.begin(), order.begin() + FLAGS_missing);
  std::sort(lost.begin(), lost.end());

  PoseRecording recording;
  for (int k = 0; k < num_frames; ++k) {
    if (std::binary_search(lost.begin(), lost.end(), k)) {
      recording.skipped.push_back({k, "State Missing"});
      continue;
    }
    const Rigid3 pose =
        Register(RegistrationMethod::kHorn, geometry, frames[k]);
    const PointErrors fit =
        ComparePoints(geometry.Transformed(pose).points(), frames[k].points());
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
  if (!truth_json.empty()) {
    out.Add(root + "-truth.json", truth_json);
    out.Add(root + "-model.csv", "label,x,y,z\n" + model_csv);
    out.Add(root + "-targets.csv", "label,x,y,z\n" + targets_csv);
    // The markers themselves, for the marker model (pivot_app --empivot).
    out.Add(root + "-empivot.txt",
            PointFramesText(root + "-empivot.txt", frames));
  }
  // Drawn after the pivot recording, which stays the same with or without.
  SpinRecording spin;
  if (FLAGS_spin_frames > 0) {
    SpinScenario spin_scenario;
    spin_scenario.num_frames = FLAGS_spin_frames;
    spin_scenario.tip_mm = tip;
    spin = GenerateSpinRecording(spin_scenario, &rng);
    const PoseRecording spin_recording = MakePoseRecording(spin.poses);
    out.Add(FLAGS_out_dir + "/spin-matrices.txt",
            PoseMatricesText(spin_recording));
    out.Add(FLAGS_out_dir + "/spin.igs.mha",
            PlusSequenceText(spin_recording, "StylusToReference"));
  }
  out.Commit();

  std::printf(
      "wrote %s-matrices.txt, %s-matrices/, %s.igs.mha, %s.csv%s (seed "
      "%llu)\n%s",
      root.c_str(), root.c_str(), root.c_str(), root.c_str(),
      truth_json.empty()
          ? ""
          : (", " + root +
             "-truth.json, -model.csv, -targets.csv, -empivot.txt")
                .c_str(),
      static_cast<unsigned long long>(FLAGS_seed), summary.c_str());
  if (FLAGS_posts == 0) {
    // A recording pivot calibration refuses (too little rotation) is a
    // valid output too: the summary says why instead of failing.
    try {
      const PivotResult result = SolvePivotAlgebraic(recording.poses);
      std::printf(
          "algebraic post %.4f %.4f %.4f, tip %.4f %.4f %.4f, rms %.4f mm, ",
          result.post.x(), result.post.y(), result.post.z(), result.tip.x(),
          result.tip.y(), result.tip.z(), result.rms_mm);
    } catch (const InputError& refused) {
      std::printf("algebraic pivot refuses it (%s), ", refused.what());
    }
  }
  std::printf("%zu frames kept\n", recording.poses.size());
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
      "[--missing=N] [--noise=MM] [--spin_frames=N]\n"
      "       [--posts=N [--revisit] [--slipped_fraction=F] [--rate_hz=HZ]]",
      ciscal::Run);
}
