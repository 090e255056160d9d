// synth_app: writes a complete synthetic PA1 data set with known truth.

#include <gflags/gflags.h>

#include <cstdio>
#include <sstream>

#include "apps/app_main.h"
#include "ciscal/core/error.h"
#include "ciscal/core/pa1_io.h"
#include "ciscal/sim/synthetic.h"

DEFINE_string(out_root, "", "File root to write, e.g. data/synth-a.");
DEFINE_uint64(seed, 1, "Seed of the random generator (std::mt19937_64).");
DEFINE_double(em_noise, 0.0, "EM marker noise, standard deviation in mm.");
DEFINE_double(optical_noise, 0.0,
              "Optical marker noise, standard deviation in mm.");
DEFINE_int32(cal_frames, 8, "Number of calibration frames.");
DEFINE_int32(pivot_frames, 12, "Number of frames of each pivot recording.");
DEFINE_double(pivot_angle_deg, 30.0,
              "Pivot tilt and spin, uniform in +- this many degrees.");

namespace ciscal {
namespace {

// Far above any recording, small enough not to fill the disk by a typo.
constexpr int kMaxFrames = 100'000;
constexpr double kMaxNoiseMm = 1000.0;

// Refuses a flag outside [lo, hi] (NaN included).
template <typename T>
void CheckFlag(const char* name, T value, T lo, T hi) {
  if (!(value >= lo && value <= hi)) {
    std::ostringstream message;
    message << "--" << name << " must be between " << lo << " and " << hi
            << ", got " << value;
    throw InputError(message.str());
  }
}

int Run(const std::vector<std::string>& args) {
  if (!args.empty() || FLAGS_out_root.empty()) {
    throw InputError("usage: synth_app --out_root=ROOT [flags] (see --help)");
  }
  CheckFlag("cal_frames", FLAGS_cal_frames, 1, kMaxFrames);
  CheckFlag("pivot_frames", FLAGS_pivot_frames, 3, kMaxFrames);
  CheckFlag("em_noise", FLAGS_em_noise, 0.0, kMaxNoiseMm);
  CheckFlag("optical_noise", FLAGS_optical_noise, 0.0, kMaxNoiseMm);
  CheckFlag("pivot_angle_deg", FLAGS_pivot_angle_deg, 0.0, 180.0);
  Pa1Scenario scenario;
  scenario.num_cal_frames = FLAGS_cal_frames;
  scenario.num_pivot_frames = FLAGS_pivot_frames;
  scenario.em_noise_mm = FLAGS_em_noise;
  scenario.optical_noise_mm = FLAGS_optical_noise;
  scenario.pivot_angle_deg = FLAGS_pivot_angle_deg;
  Rng rng(FLAGS_seed);
  const Pa1Dataset data = GeneratePa1Dataset(scenario, &rng);
  const std::string& root = FLAGS_out_root;
  WriteCalBody(root + "-calbody.txt", data.calbody);
  WriteCalReadings(root + "-calreadings.txt", data.calreadings);
  WriteEmPivot(root + "-empivot.txt", data.empivot);
  WriteOptPivot(root + "-optpivot.txt", data.optpivot);
  WriteOutput1(root + "-output1.txt", data.truth);
  WriteAuxiliary(root + "-auxilliary1.txt", data.auxiliary);
  std::printf(
      "wrote %s-{calbody,calreadings,empivot,optpivot,output1,"
      "auxilliary1}.txt (seed %llu)\n",
      root.c_str(), static_cast<unsigned long long>(FLAGS_seed));
  return 0;
}

}  // namespace
}  // namespace ciscal

int main(int argc, char** argv) {
  return ciscal::AppMain(
      argc, argv,
      "Writes a synthetic PA1 data set (all four inputs, the true output1 and "
      "an auxilliary1 file with the true posts) from known poses.\n"
      "Usage: synth_app --out_root=ROOT [--seed=N] [--em_noise=MM] "
      "[--optical_noise=MM]",
      ciscal::Run);
}
