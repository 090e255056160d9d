// scale_bench: how the apps' cost grows with the recording's length (issue
// 15). Writes seeded synthetic recordings of 10^3 ... 10^6 frames into a
// temporary folder, runs the apps on them as a user does, one process each,
// and prints the wall time, the CPU time per frame and the peak resident
// memory, as GNU time (/usr/bin/time) reports them for its child. (The
// kernel's ru_maxrss of a child forked from this process counts this
// process's memory too, held until the exec: 1.2 GB after the 10^6-frame
// recordings.)
// Also times, in this process, the all-pairs spreads and the dense
// ceres::Covariance they replaced, as the baseline measured in the same run.
// Not a test: it prints figures (bench/results/scale.txt).

#include <gflags/gflags.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "apps/app_main.h"
#include "ciscal/core/error.h"
#include "ciscal/core/pa1_io.h"
#include "ciscal/core/pose_io.h"
#include "ciscal/sim/synthetic.h"
#include "ciscal/solvers/pivot/pose_spread.h"
#include "ciscal/solvers/registration/registration.h"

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
  double cpu_s = 0.0;  // user + system: what an idle machine's wall time is
  double max_rss_mb = 0.0;
};

// Runs `argv` with stdout and stderr sent to `log`.
ChildRun RunChild(const std::vector<std::string>& argv,
                  const std::string& log) {
  const std::string usage_file = log + ".time";
  std::vector<std::string> timed = {"/usr/bin/time", "-f", "%M %U %S", "-o",
                                    usage_file};
  timed.insert(timed.end(), argv.begin(), argv.end());
  std::fflush(nullptr);  // or the child inherits and repeats our output
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    std::freopen(log.c_str(), "w", stdout);
    std::freopen(log.c_str(), "a", stderr);
    std::vector<char*> args;
    for (const std::string& arg : timed) {
      args.push_back(const_cast<char*>(arg.c_str()));
    }
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ChildRun run;
  run.wall_s = Seconds(start);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  // The last line is "KB user_s system_s" (a line before it may say that
  // the command exited with a non-zero status).
  std::ifstream in(usage_file);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  double kb = 0.0, user_s = 0.0, system_s = 0.0;
  if (std::sscanf(last.c_str(), "%lf %lf %lf", &kb, &user_s, &system_s) != 3) {
    throw InputError("cannot read " + usage_file +
                     " (is GNU time installed as /usr/bin/time?)");
  }
  run.max_rss_mb = kb / 1024.0;
  run.cpu_s = user_s + system_s;
  return run;
}

// A pivot recording of `frames` frames: poses for the pose readers, markers
// for the joint model.
SyntheticPivot Recording(int frames, int markers, double sigma) {
  Rng rng(FLAGS_seed);
  PivotScenario scenario;
  scenario.num_frames = frames;
  scenario.num_markers = markers;
  scenario.noise_sigma_mm = sigma;
  return GeneratePivotRecording(scenario, &rng);
}

void PrintRun(const char* what, int frames, const ChildRun& run) {
  std::printf("%-34s %9d %9.3f %9.3f %12.2f %10.1f %5d\n", what, frames,
              run.wall_s, run.cpu_s, 1e6 * run.cpu_s / frames, run.max_rss_mb,
              run.exit_code);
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
  // The machine may be shared: CPU time (user + system of the child) is the
  // figure to compare with the goals, wall time is printed beside it.
  std::printf("%-34s %9s %9s %9s %12s %10s %5s\n", "run", "frames", "wall s",
              "cpu s", "cpu us/frame", "max RSS MB", "exit");

  for (int frames = 1000; frames <= FLAGS_max_pose_frames; frames *= 10) {
    const SyntheticPivot rec = Recording(frames, 6, 0.25);
    // Poses as a tracker reports them: the tool registered onto the noisy
    // markers (the true poses would fit with no residual at all).
    std::vector<Rigid3> measured;
    measured.reserve(frames);
    for (const PointCloud& frame : rec.frames) {
      measured.push_back(
          Register(RegistrationMethod::kHorn, rec.geometry, frame));
    }
    const std::string csv = dir + "/pivot.csv";
    WritePoseCsv(csv, MakePoseRecording(measured));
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
    // pa1_app on a data set whose EM and optical pivots have `frames` frames.
    Pa1Scenario pa1;
    pa1.num_pivot_frames = frames;
    pa1.em_noise_mm = pa1.optical_noise_mm = 0.25;
    Rng rng(FLAGS_seed);
    const Pa1Dataset set = GeneratePa1Dataset(pa1, &rng);
    WriteCalBody(root + "-calbody.txt", set.calbody);
    WriteCalReadings(root + "-calreadings.txt", set.calreadings);
    WriteEmPivot(root + "-empivot.txt", set.empivot);
    // The optical pivot stays at 12 frames: 10^6 would exceed the readers'
    // 256 MiB (14 points a frame), the EM one is 174 MB.
    std::vector<OptFrame> optpivot(set.optpivot.begin(),
                                   set.optpivot.begin() + 12);
    WriteOptPivot(root + "-optpivot.txt", optpivot);
    PrintRun("pa1_app (empivot of that many)", frames,
             RunChild({CISCAL_PA1_APP, root, "--output_dir=" + dir + "/out"},
                      dir + "/log"));
    for (const char* suffix : {"-calbody.txt", "-calreadings.txt",
                               "-empivot.txt", "-optpivot.txt"}) {
      std::filesystem::remove(root + suffix);
    }
  }
  std::printf("\n");
  for (int frames = 100; frames <= FLAGS_max_joint_frames; frames *= 10) {
    const SyntheticPivot rec = Recording(frames, 6, 0.25);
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
    const SyntheticPivot rec = Recording(frames, 6, 0.25);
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
  return ciscal::AppMainFlagsOnly(
      argc, argv,
      "Wall time, time per frame and peak memory of pivot_app at 10^3 ... "
      "10^6 frames.\n"
      "Usage: scale_bench [--max_pose_frames=1000000] "
      "[--max_joint_frames=10000] [--max_brute_frames=10000] [--tmp_dir=DIR]",
      [] {
        ciscal::CheckFlagRange("max_pose_frames", FLAGS_max_pose_frames, 1000,
                               1e7);
        ciscal::CheckFlagRange("max_joint_frames", FLAGS_max_joint_frames, 100,
                               1e6);
        ciscal::CheckFlagRange("max_brute_frames", FLAGS_max_brute_frames, 0,
                               1e6);
        return ciscal::Run();
      });
}
