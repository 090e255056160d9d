// scale_bench: how the apps' cost grows with the recording's length (issue
// 15). Writes seeded synthetic recordings of 10^3 ... 10^6 frames into a
// temporary folder, runs the apps on them as a user does, one process each,
// and prints the wall time, the time per frame and the peak resident memory
// (the kernel's ru_maxrss of the child, what /usr/bin/time -v reports).
// Also times, in this process, the all-pairs spreads and the dense
// ceres::Covariance they replaced, as the baseline measured in the same run.
// Not a test: it prints figures (bench/results/scale.txt).

#include <gflags/gflags.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "ciscal/core/pa1_io.h"
#include "ciscal/core/pose_io.h"
#include "ciscal/sim/synthetic.h"
#include "ciscal/solvers/pose_spread.h"

DEFINE_uint64(seed, 1, "Seed of the recordings (std::mt19937_64).");
DEFINE_int32(max_pose_frames, 1000000, "Largest pose recording (10^k).");
DEFINE_int32(max_joint_frames, 10000,
             "Largest marker recording for the "
             "joint model (10^k).");
DEFINE_int32(max_brute_frames, 10000,
             "Largest recording on which the all-pairs baseline is timed.");
DEFINE_string(tmp_dir, "/tmp",
              "Where the recordings are written (deleted "
              "after each size).");

namespace ciscal {
namespace {

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

struct ChildRun {
  int exit_code = -1;
  double wall_s = 0.0;
  double max_rss_mb = 0.0;
};

// Runs `argv` with stdout and stderr sent to `log`.
ChildRun RunChild(const std::vector<std::string>& argv,
                  const std::string& log) {
  std::fflush(nullptr);  // or the child inherits and repeats our output
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    std::freopen(log.c_str(), "w", stdout);
    std::freopen(log.c_str(), "a", stderr);
    std::vector<char*> args;
    for (const std::string& arg : argv) {
      args.push_back(const_cast<char*>(arg.c_str()));
    }
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  ChildRun run;
  run.wall_s = Seconds(start);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.max_rss_mb = usage.ru_maxrss / 1024.0;
  return run;
}

// A pivot recording of `frames` frames: poses for the pose readers, markers
// for the joint model.
PivotRecording Recording(int frames, int markers, double sigma) {
  Rng rng(FLAGS_seed);
  PivotScenario scenario;
  scenario.num_frames = frames;
  scenario.num_markers = markers;
  scenario.noise_sigma_mm = sigma;
  return GeneratePivotRecording(scenario, &rng);
}

void PrintRun(const char* what, int frames, const ChildRun& run) {
  std::printf("%-34s %9d %9.3f %12.2f %10.1f %5d\n", what, frames, run.wall_s,
              1e6 * run.wall_s / frames, run.max_rss_mb, run.exit_code);
  std::fflush(stdout);
}

int Run() {
  const std::string dir =
      FLAGS_tmp_dir + "/ciscal-scale-" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  std::printf(
      "scale_bench --seed=%llu (PivotScenario: 6 markers, +-30 deg, "
      "noise 0.25 mm)\n\n",
      static_cast<unsigned long long>(FLAGS_seed));
  std::printf("%-34s %9s %9s %12s %10s %5s\n", "run", "frames", "wall s",
              "us/frame", "max RSS MB", "exit");

  for (int frames = 1000; frames <= FLAGS_max_pose_frames; frames *= 10) {
    const PivotRecording rec = Recording(frames, 6, 0.25);
    const std::string csv = dir + "/pivot.csv";
    WritePoseCsv(csv, MakePoseRecording(rec.poses));
    PrintRun("pivot_app --poses=CSV --method=horn", frames,
             RunChild({CISCAL_PIVOT_APP, "--poses=" + csv, "--method=horn"},
                      dir + "/log"));
    PrintRun("pivot_app --poses=CSV (pose model)", frames,
             RunChild({CISCAL_PIVOT_APP, "--poses=" + csv}, dir + "/log"));
    std::filesystem::remove(csv);
    EmPivot empivot;
    empivot.frames = rec.frames;
    const std::string root = dir + "/big";
    WriteEmPivot(root + "-empivot.txt", empivot);
    PrintRun("pivot_app --empivot --method=horn", frames,
             RunChild({CISCAL_PIVOT_APP, "--empivot=" + root + "-empivot.txt",
                       "--method=horn"},
                      dir + "/log"));
    std::filesystem::remove(root + "-empivot.txt");
  }
  std::printf("\n");
  for (int frames = 100; frames <= FLAGS_max_joint_frames; frames *= 10) {
    const PivotRecording rec = Recording(frames, 6, 0.25);
    EmPivot empivot;
    empivot.frames = rec.frames;
    const std::string path = dir + "/joint-empivot.txt";
    WriteEmPivot(path, empivot);
    PrintRun("pivot_app --empivot (joint model)", frames,
             RunChild({CISCAL_PIVOT_APP, "--empivot=" + path}, dir + "/log"));
    std::filesystem::remove(path);
  }

  std::printf(
      "\nspreads in this process: all pairs (before) against "
      "pose_spread (after)\n");
  std::printf("%9s %14s %14s %9s\n", "frames", "all pairs s", "k-d tree s",
              "equal");
  for (int frames = 1000; frames <= FLAGS_max_pose_frames; frames *= 10) {
    const PivotRecording rec = Recording(frames, 6, 0.25);
    auto start = std::chrono::steady_clock::now();
    const PoseSpread fast = MeasurePoseSpread(rec.poses);
    const double fast_s = Seconds(start);
    if (frames > FLAGS_max_brute_frames) {
      std::printf("%9d %14s %14.4f %9s\n", frames, "-", fast_s, "-");
      continue;
    }
    start = std::chrono::steady_clock::now();
    const PoseSpread brute = MeasurePoseSpreadAllPairs(rec.poses);
    const double brute_s = Seconds(start);
    std::printf("%9d %14.4f %14.4f %9s\n", frames, brute_s, fast_s,
                brute.rotation_deg == fast.rotation_deg &&
                        brute.translation_mm == fast.translation_mm
                    ? "yes"
                    : "NO");
  }
  std::filesystem::remove_all(dir);
  return 0;
}

}  // namespace
}  // namespace ciscal

int main(int argc, char** argv) {
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  return ciscal::Run();
}
