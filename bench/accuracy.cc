// accuracy: sweeps noise sigma x outlier fraction x pivot method over seeded
// synthetic recordings and writes the post and tip RMSE beside the
// Cramér–Rao bound; merges the per-trial files of shards.

#include <gflags/gflags.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

#include "apps/app_main.h"
#include "bench/accuracy_sweep.h"
#include "bench/distortion_sweep.h"
#include "bench/registration_sweep.h"
#include "ciscal/core/error.h"
#include "ciscal/core/file_util.h"
#include "ciscal/core/text_reader.h"

DEFINE_string(sigmas, "0,0.1,0.25,0.5,1",
              "Isotropic marker noise sigmas (mm per axis), comma-separated.");
DEFINE_string(outlier_fractions, "0",
              "Fractions of frames whose tip slipped, comma-separated.");
DEFINE_string(methods, "all", "Pivot methods, comma-separated, or all.");
DEFINE_int32(trials, 200, "Trials per cell (before sharding).");
DEFINE_uint64(seed, 1, "Base seed; trial i uses seed_seq(seed, i).");
DEFINE_int32(threads, 2, "Worker threads.");
DEFINE_string(shard, "0/1", "i/N: run the i-th of N slices of the trials.");
DEFINE_string(out, "accuracy.csv", "Aggregated CSV to write.");
DEFINE_string(trials_out, "",
              "Per-trial CSV to write (exact; the input of --merge).");
DEFINE_bool(merge, false,
            "Merge the per-trial CSVs given as arguments instead of running.");
DEFINE_int32(markers, 6, "Markers on the probe.");
DEFINE_int32(frames, 12, "Frames per recording.");
DEFINE_double(pivot_angle_deg, 30.0, "Tilt and spin uniform in +- this.");
DEFINE_string(axis_sigma, "0,0,0",
              "Extra anisotropic noise sigma per tracker axis x,y,z (mm).");
DEFINE_double(glitch_fraction, 0.0,
              "Share of single marker measurements that glitch 2-10 mm.");
DEFINE_double(distortion, 0.0, "EM field distortion strength (e.g. 0.01).");
DEFINE_string(sweep, "pivot",
              "pivot: the pivot sweep; registration: Horn and SVD FRE/TRE "
              "beside Fitzpatrick's predictions (uses --sigmas, --trials, "
              "--seed, --points, --out); distortion: EM post errors with and "
              "without the fitted distortion correction on synthetic PA1 "
              "data (uses --strengths, --sigmas, --trials, --seed, "
              "--threads, --out).");
DEFINE_string(points, "4,6,8,16,32",
              "Registration sweep: numbers of fiducials, comma-separated.");
DEFINE_string(strengths, "0,1,2,4",
              "Distortion sweep: RMS strengths (mm) of the random degree-3 "
              "polynomial distortion over the calibration volume.");

namespace ciscal {
namespace {

std::vector<double> ParseList(const std::string& flag,
                              const std::string& text) {
  if (text.empty()) throw InputError("--" + flag + " is empty");
  std::vector<double> values;
  for (const std::string& item : SplitAndTrim(text, ',')) {
    double value = 0.0;
    if (!ParseFiniteDouble(item, &value) || value < 0) {
      throw InputError("--" + flag + ": '" + item +
                       "' is not a non-negative number");
    }
    values.push_back(value);
  }
  return values;
}

void ParseShard(const std::string& text, int* shard, int* num_shards) {
  const std::vector<std::string> parts = SplitAndTrim(text, '/');
  uint64_t i = 0, n = 0;
  if (parts.size() != 2 || !ParseUnsignedInteger(parts[0], &i) ||
      !ParseUnsignedInteger(parts[1], &n) || n < 1 || i >= n ||
      n > static_cast<uint64_t>(std::numeric_limits<int>::max())) {
    throw InputError("--shard must be i/N with 0 <= i < N, got '" + text + "'");
  }
  *shard = static_cast<int>(i);
  *num_shards = static_cast<int>(n);
}

template <typename Write>
void WriteFile(const std::string& path, const Write& write) {
  std::ostringstream out;
  write(out);
  WriteFileAtomically(path, out.str());
}

// Prints trials done and an estimate of the time left, to stderr.
ProgressCallback ProgressPrinter() {
  const auto start = std::chrono::steady_clock::now();
  return [start](int64_t done, int64_t total) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    const double left = done > 0 ? elapsed * (total - done) / done : 0.0;
    std::fprintf(stderr, "  %lld/%lld trials, %.0f s elapsed, ~%.0f s left\n",
                 static_cast<long long>(done), static_cast<long long>(total),
                 elapsed, left);
  };
}

bool FlagGiven(const char* name) {
  return !gflags::GetCommandLineFlagInfoOrDie(name).is_default;
}

int RunDistortion() {
  DistortionSweepConfig config;
  config.strengths_mm = ParseList("strengths", FLAGS_strengths);
  // The pivot sweep's defaults for these would make this sweep slow: a trial
  // here is a distortion fit and two Ceres solves.
  if (FlagGiven("sigmas")) config.sigmas_mm = ParseList("sigmas", FLAGS_sigmas);
  if (FlagGiven("trials")) config.trials = FLAGS_trials;
  if (config.trials < 1 || FLAGS_threads < 1) {
    throw InputError("--trials and --threads must be >= 1");
  }
  config.base_seed = FLAGS_seed;
  config.threads = FLAGS_threads;
  std::printf(
      "distortion sweep: base seed %llu, %d trials per cell, %d threads, "
      "degree-%d distortion over the calibration volume\n",
      static_cast<unsigned long long>(config.base_seed), config.trials,
      config.threads, config.distortion_degree);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<DistortionSummary> rows =
      RunDistortionSweep(config, ProgressPrinter());
  std::printf(
      "ran %zu trials in %.1f s\n",
      config.strengths_mm.size() * config.sigmas_mm.size() * config.trials,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count());
  WriteFile(FLAGS_out,
            [&](std::ostream& out) { WriteDistortionCsv(rows, out); });
  PrintDistortionTable(rows, std::cout);
  std::printf("wrote %s\n", FLAGS_out.c_str());
  return 0;
}

int RunRegistration() {
  RegistrationSweepConfig config;
  config.sigmas_mm = ParseList("sigmas", FLAGS_sigmas);
  config.num_points.clear();
  for (double n : ParseList("points", FLAGS_points)) {
    if (n < 3 || n != std::floor(n)) {
      throw InputError("--points must be whole numbers >= 3");
    }
    config.num_points.push_back(static_cast<int>(n));
  }
  if (FLAGS_trials < 1) throw InputError("--trials must be >= 1");
  config.trials = FLAGS_trials;
  config.base_seed = FLAGS_seed;
  std::printf("registration sweep: base seed %llu, %d trials per cell\n",
              static_cast<unsigned long long>(config.base_seed), config.trials);
  const std::vector<RegistrationSummary> rows = RunRegistrationSweep(config);
  WriteFile(FLAGS_out,
            [&](std::ostream& out) { WriteRegistrationCsv(rows, out); });
  std::printf("%-5s %4s %6s %10s %10s %10s %10s\n", "reg", "N", "sigma", "FRE",
              "FRE pred", "TRE", "TRE pred");
  for (const RegistrationSummary& r : rows) {
    std::printf("%-5s %4d %6.2f %10.4f %10.4f %10.4f %10.4f\n",
                RegistrationMethodName(r.method), r.num_points, r.sigma_mm,
                r.fre_rms_mm, r.fre_predicted_mm, r.tre_rms_mm,
                r.tre_predicted_mm);
  }
  std::printf("wrote %s\n", FLAGS_out.c_str());
  return 0;
}

int Run(const std::vector<std::string>& args) {
  if (FLAGS_sweep == "registration") {
    if (!args.empty()) throw InputError("unexpected arguments (see --help)");
    return RunRegistration();
  }
  if (FLAGS_sweep == "distortion") {
    if (!args.empty()) throw InputError("unexpected arguments (see --help)");
    return RunDistortion();
  }
  if (FLAGS_sweep != "pivot") {
    throw InputError("--sweep must be pivot, registration or distortion");
  }
  std::vector<TrialRecord> records;
  if (FLAGS_merge) {
    if (args.empty()) throw InputError("--merge needs per-trial CSV files");
    for (const std::string& path : args) {
      const std::vector<TrialRecord> shard = ReadTrialsCsv(path);
      records.insert(records.end(), shard.begin(), shard.end());
    }
    std::printf("merged %zu records from %zu files\n", records.size(),
                args.size());
  } else {
    if (!args.empty()) throw InputError("unexpected arguments (see --help)");
    SweepConfig config;
    config.sigmas_mm = ParseList("sigmas", FLAGS_sigmas);
    config.outlier_fractions =
        ParseList("outlier_fractions", FLAGS_outlier_fractions);
    for (double fraction : config.outlier_fractions) {
      if (fraction > 0.5) {
        throw InputError("--outlier_fractions must be at most 0.5");
      }
    }
    config.methods = SelectBenchMethods(FLAGS_methods);
    if (FLAGS_trials < 1 || FLAGS_threads < 1 || FLAGS_markers < 3 ||
        FLAGS_frames < 3) {
      throw InputError(
          "--trials and --threads must be >= 1, --markers and --frames >= 3");
    }
    config.trials = FLAGS_trials;
    config.base_seed = FLAGS_seed;
    config.threads = FLAGS_threads;
    ParseShard(FLAGS_shard, &config.shard, &config.num_shards);
    config.scenario.num_markers = FLAGS_markers;
    config.scenario.num_frames = FLAGS_frames;
    config.scenario.pivot_angle_deg = FLAGS_pivot_angle_deg;
    const std::vector<double> axis = ParseList("axis_sigma", FLAGS_axis_sigma);
    if (axis.size() != 3) throw InputError("--axis_sigma needs 3 values");
    config.scenario.noise.axis_sigma_mm = Vec3(axis[0], axis[1], axis[2]);
    config.scenario.noise.glitch_fraction = FLAGS_glitch_fraction;
    config.scenario.noise.distortion = FLAGS_distortion;

    std::printf(
        "accuracy: base seed %llu, shard %d/%d, %d trials per cell, %d "
        "threads, %d markers x %d frames, +-%.0f deg\n",
        static_cast<unsigned long long>(config.base_seed), config.shard,
        config.num_shards, config.trials, config.threads, FLAGS_markers,
        FLAGS_frames, FLAGS_pivot_angle_deg);
    const auto start = std::chrono::steady_clock::now();
    records = RunSweep(config, ProgressPrinter());
    std::printf(
        "ran %zu method trials in %.1f s\n", records.size(),
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count());
  }
  if (!FLAGS_trials_out.empty()) {
    WriteFile(FLAGS_trials_out,
              [&](std::ostream& out) { WriteTrialsCsv(records, out); });
  }
  const std::vector<CellSummary> rows = Aggregate(records);
  WriteFile(FLAGS_out, [&](std::ostream& out) { WriteSummaryCsv(rows, out); });
  PrintSummaryTable(rows, std::cout);
  std::printf("wrote %s%s%s\n", FLAGS_out.c_str(),
              FLAGS_trials_out.empty() ? "" : " and ",
              FLAGS_trials_out.c_str());
  return 0;
}

}  // namespace
}  // namespace ciscal

int main(int argc, char** argv) {
  return ciscal::AppMain(
      argc, argv,
      "Accuracy of pivot calibration methods on seeded synthetic recordings.\n"
      "Run:   accuracy [--sigmas=0,0.5] [--outlier_fractions=0,0.3] "
      "[--trials=200] [--seed=1] [--threads=2] [--shard=i/N] "
      "[--out=accuracy.csv] [--trials_out=trials.csv]\n"
      "Merge: accuracy --merge --out=merged.csv shard0.csv shard1.csv ...\n"
      "Registration: accuracy --sweep=registration [--points=4,8] "
      "[--sigmas=0.5] [--trials=1000] [--out=registration.csv]\n"
      "Distortion: accuracy --sweep=distortion [--strengths=0,1,2,4] "
      "[--sigmas=0.1,0.25,0.5] [--trials=100] [--threads=2] "
      "[--out=distortion.csv]\n"
      "(shards must be run with --trials_out; merged figures equal a single "
      "run's exactly)",
      ciscal::Run);
}
