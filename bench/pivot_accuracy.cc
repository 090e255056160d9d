// Seeded Monte-Carlo comparison of the pivot calibration methods on the
// simulation (6 markers, 12 frames, +-30 degree pivoting, 0.5 mm
// marker noise): post RMSE against the truth, 95%-ellipsoid coverage of the
// post, and the same with 20% of the frames slipped by 5-20 mm.
//
//   pivot_accuracy --trials=1000 --seed=1 --outlier_loss=cauchy
//       --pose_loss_scale=3 --marker_loss_scale=1.5

#include <gflags/gflags.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "apps/app_main.h"
#include "ciscal/core/error.h"
#include "ciscal/sim/random.h"
#include "ciscal/sim/synthetic.h"
#include "ciscal/solvers/methods/pivot_methods.h"

DEFINE_int32(trials, 1000, "Monte-Carlo trials per scenario");
DEFINE_uint64(seed, 1, "base seed; trial i draws from TrialRng(seed, i)");
DEFINE_double(noise_mm, 0.5, "marker noise sigma (mm)");
DEFINE_string(outlier_loss, "cauchy", "robust loss for the outlier scenario");
DEFINE_double(pose_loss_scale, 3.0, "loss scale (mm) of the pose model");
DEFINE_double(marker_loss_scale, 1.5,
              "loss scale (mm, frame RMS marker distance) of the marker model");

namespace ciscal {
namespace {

struct Tally {
  double squared_error = 0.0;
  int covered = 0;
  int exact_rejections = 0;  // rejected frames == slipped frames
  int trials = 0;
  double Rmse() const { return std::sqrt(squared_error / trials); }
};

void Run(const char* title, double outlier_fraction, const LossOptions& pose,
         const LossOptions& markers) {
  const PivotMethodInfo* methods[] = {&FindPivotMethod("algebraic"),
                                      &FindPivotMethod("pose"),
                                      &FindPivotMethod("markers")};
  Tally tallies[3];
  for (int trial = 0; trial < FLAGS_trials; ++trial) {
    Rng rng = TrialRng(FLAGS_seed, trial);
    PivotScenario scenario;
    scenario.noise_sigma_mm = FLAGS_noise_mm;
    scenario.outlier_fraction = outlier_fraction;
    const SyntheticPivot rec = GeneratePivotRecording(scenario, &rng);
    for (int m = 0; m < 3; ++m) {
      PivotCalibrationOptions options;
      options.refine.loss = m == 2 ? markers : pose;
      const PivotEstimate estimate =
          EstimatePivot(*methods[m], rec.frames, options);
      const Vec3 error = estimate.pivot.post - rec.post;
      Tally& tally = tallies[m];
      tally.squared_error += error.squaredNorm();
      tally.covered +=
          estimate.post.valid &&
          MahalanobisSquared(estimate.post, error) <= kChiSquare3Dof95;
      tally.exact_rejections += estimate.rejected_frames == rec.outlier_frames;
      ++tally.trials;
    }
  }
  std::printf("%s (seed %llu, trials 0..%d, sigma %.2f mm)\n", title,
              static_cast<unsigned long long>(FLAGS_seed), FLAGS_trials - 1,
              FLAGS_noise_mm);
  std::printf("  %-10s %-9s %-8s %10s %10s %14s\n", "method", "loss", "scale",
              "post RMSE", "95% cover", "rejected==true");
  for (int m = 0; m < 3; ++m) {
    const LossOptions& loss = m == 2 ? markers : pose;
    const bool closed_form = !methods[m]->takes_loss;
    std::printf("  %-10s %-9s %-8.2f %10.4f %9.1f%% %13.1f%%\n", methods[m]->id,
                closed_form ? "-" : LossTypeToString(loss.type),
                closed_form ? 0.0 : loss.scale_mm, tallies[m].Rmse(),
                100.0 * tallies[m].covered / tallies[m].trials,
                100.0 * tallies[m].exact_rejections / tallies[m].trials);
  }
  std::printf("  algebraic / markers post RMSE ratio: %.3f\n\n",
              tallies[0].Rmse() / tallies[2].Rmse());
}

int RunAll(const std::vector<std::string>& args) {
  if (!args.empty()) throw InputError("unexpected arguments (see --help)");
  CheckFlagRange("trials", FLAGS_trials, 1, 1e7);
  CheckFlagRange("noise_mm", FLAGS_noise_mm, 0.0, 100.0);
  const LossType outlier_loss = ParseLossType(FLAGS_outlier_loss);
  const LossOptions pose{outlier_loss, FLAGS_pose_loss_scale, 1.0};
  const LossOptions markers{outlier_loss, FLAGS_marker_loss_scale, 1.0};
  pose.Validate();
  markers.Validate();
  const LossOptions trivial;
  Run("Gaussian noise", 0.0, trivial, trivial);
  Run("20% slipped frames, least squares", 0.2, trivial, trivial);
  Run("20% slipped frames, robust", 0.2, pose, markers);
  return 0;
}

}  // namespace
}  // namespace ciscal

int main(int argc, char** argv) {
  return ciscal::AppMain(
      argc, argv,
      "Seeded Monte-Carlo comparison of the closed form, the pose model and "
      "the joint marker model: post RMSE, 95% coverage, rejections.\n"
      "Usage: pivot_accuracy [--trials=1000] [--seed=1] [--noise_mm=0.5] "
      "[--outlier_loss=cauchy] [--pose_loss_scale=3] "
      "[--marker_loss_scale=1.5]",
      ciscal::RunAll);
}
