// robust_choice: the measurement behind the robust estimator's defaults
// (ciscal/solvers/estimators/pivot_robust.h): post RMSE of each loss x
// rejection quantile, for the pose and the marker model, against least squares
// on the true inliers (the oracle) and scikit-surgery's RANSAC, on seeded
// synthetic scenarios; with --real, the share of the real recording's frames
// each choice rejects. Trial i of a scenario draws its recording from
// TrialRng(seed, i) (ciscal/sim/random.h) and seeds the consensus and
// scikit-surgery's RANSAC with seed + i.

#include <gflags/gflags.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "apps/app_main.h"
#include "ciscal/core/error.h"
#include "ciscal/core/pose_io.h"
#include "ciscal/core/string_util.h"
#include "ciscal/core/text_reader.h"
#include "ciscal/sim/random.h"
#include "ciscal/sim/synthetic.h"
#include "ciscal/solvers/estimators/pivot_joint.h"
#include "ciscal/solvers/estimators/pivot_robust.h"
#include "ciscal/solvers/estimators/pivot_sksurgery_ransac.h"
#include "ciscal/solvers/optim/robust_loss.h"
#include "ciscal/solvers/pivot/probe_poses.h"
#include "ciscal/solvers/registration/registration.h"

DEFINE_int32(trials, 100, "Trials per scenario.");
DEFINE_uint64(seed, 5000, "Seed of trial 0.");
DEFINE_string(losses, "cauchy,tukey,huber,arctan,softl1", "Losses.");
DEFINE_string(quantiles, "0.95,0.99,0.999", "Rejection quantiles.");
DEFINE_string(real, "", "The real recording (a folder of 4x4 files).");

namespace ciscal {
namespace {

// Rejection quantiles: numbers in [0.5, 0.99999].
std::vector<double> ParseQuantiles(const std::string& text) {
  std::vector<double> quantiles;
  for (const std::string& item : SplitAndTrim(text, ',')) {
    double quantile = 0.0;
    if (!ParseFiniteDouble(item, &quantile)) {
      throw InputError("--quantiles: '" + item + "' is not a number");
    }
    CheckFlagRange("quantiles", quantile, 0.5, 0.99999);
    quantiles.push_back(quantile);
  }
  return quantiles;
}

struct Scenario {
  const char* name;
  int frames;
  double outliers;
  double sigma_mm;
};

std::vector<Rigid3> TrackerPoses(const SyntheticPivot& rec) {
  std::vector<Rigid3> poses;
  for (const PointCloud& frame : rec.frames) {
    poses.push_back(Register(RegistrationMethod::kHorn, rec.geometry, frame));
  }
  return poses;
}

RobustPivotOptions Options(const std::string& loss, double quantile,
                           uint64_t seed) {
  RobustPivotOptions options;
  options.loss.type = ParseLossType(loss);
  options.rejection_quantile = quantile;
  options.consensus.inlier_quantile = quantile;
  options.consensus.seed = seed;
  options.refine.compute_covariance = false;
  return options;
}

void RunScenario(const Scenario& scenario,
                 const std::vector<std::string>& losses,
                 const std::vector<double>& quantiles) {
  const size_t cells = losses.size() * quantiles.size();
  std::vector<double> pose_squares(cells), marker_squares(cells);
  double oracle_pose = 0.0, oracle_markers = 0.0, ransac = 0.0;
  int ransac_failures = 0;
  for (int trial = 0; trial < FLAGS_trials; ++trial) {
    const uint64_t seed = FLAGS_seed + trial;
    Rng rng = TrialRng(FLAGS_seed, trial);
    PivotScenario generator;
    generator.num_frames = scenario.frames;
    generator.outlier_fraction = scenario.outliers;
    generator.noise_sigma_mm = scenario.sigma_mm;
    const SyntheticPivot rec = GeneratePivotRecording(generator, &rng);
    const std::vector<Rigid3> poses = TrackerPoses(rec);
    std::vector<Rigid3> inlier_poses;
    std::vector<PointCloud> inlier_frames;
    for (int k = 0; k < scenario.frames; ++k) {
      if (std::binary_search(rec.outlier_frames.begin(),
                             rec.outlier_frames.end(), k)) {
        continue;
      }
      inlier_poses.push_back(poses[k]);
      inlier_frames.push_back(rec.frames[k]);
    }
    oracle_pose +=
        (SolvePivotAlgebraic(inlier_poses).post - rec.post).squaredNorm();
    const ProbePoses probe =
        EstimateProbePoses(inlier_frames, RegistrationMethod::kHorn);
    RefineOptions least_squares;
    least_squares.compute_covariance = false;
    oracle_markers +=
        (RefinePivotJoint(inlier_frames, probe,
                          SolvePivotAlgebraic(probe.poses), least_squares)
             .pivot.post -
         rec.post)
            .squaredNorm();
    SksurgeryRansacOptions ransac_options;
    ransac_options.seed = seed;
    try {
      ransac += (SolvePivotSksurgeryRansac(poses, ransac_options).pivot.post -
                 rec.post)
                    .squaredNorm();
    } catch (const InputError&) {
      ++ransac_failures;
    }
    for (size_t l = 0; l < losses.size(); ++l) {
      for (size_t q = 0; q < quantiles.size(); ++q) {
        const RobustPivotOptions options =
            Options(losses[l], quantiles[q], seed);
        const size_t cell = l * quantiles.size() + q;
        pose_squares[cell] +=
            (EstimatePivotRobustFromPoses(poses, options).estimate.pivot.post -
             rec.post)
                .squaredNorm();
        marker_squares[cell] +=
            (EstimatePivotRobust(rec.frames, options).estimate.pivot.post -
             rec.post)
                .squaredNorm();
      }
    }
  }
  const double n = FLAGS_trials;
  const double pose_oracle = std::sqrt(oracle_pose / n);
  const double marker_oracle = std::sqrt(oracle_markers / n);
  std::printf(
      "\n%s: %d frames, %.0f%% slipped 5-20 mm, marker sigma %.2f mm, seeds "
      "%lu..%lu\n",
      scenario.name, scenario.frames, 100 * scenario.outliers,
      scenario.sigma_mm, static_cast<unsigned long>(FLAGS_seed),
      static_cast<unsigned long>(FLAGS_seed + FLAGS_trials - 1));
  std::printf(
      "  oracle (least squares on the true inliers): pose %.4f mm, "
      "markers %.4f mm\n",
      pose_oracle, marker_oracle);
  std::printf(
      "  scikit-surgery RANSAC: %.4f mm (%.2fx the pose oracle), %d "
      "failures left out\n",
      std::sqrt(ransac / (n - ransac_failures)),
      std::sqrt(ransac / (n - ransac_failures)) / pose_oracle, ransac_failures);
  std::printf("  %-8s %-8s %12s %8s %12s %8s\n", "loss", "quantile",
              "pose RMSE", "/oracle", "markers RMSE", "/oracle");
  for (size_t l = 0; l < losses.size(); ++l) {
    for (size_t q = 0; q < quantiles.size(); ++q) {
      const size_t cell = l * quantiles.size() + q;
      const double pose = std::sqrt(pose_squares[cell] / n);
      const double markers = std::sqrt(marker_squares[cell] / n);
      std::printf("  %-8s %-8g %12.4f %8.3f %12.4f %8.3f\n", losses[l].c_str(),
                  quantiles[q], pose, pose / pose_oracle, markers,
                  markers / marker_oracle);
    }
  }
}

void RunReal(const std::string& dir, const std::vector<std::string>& losses,
             const std::vector<double>& quantiles) {
  const PoseRecording recording = ReadPoseRecording(dir);
  const double n = static_cast<double>(recording.poses.size());
  std::printf("\nreal recording %s (%zu frames): frames rejected\n",
              dir.c_str(), recording.poses.size());
  for (const std::string& loss : losses) {
    std::printf("  %-8s", loss.c_str());
    for (double quantile : quantiles) {
      const RobustPivotEstimate robust = EstimatePivotRobustFromPoses(
          recording.poses, Options(loss, quantile, 1));
      std::printf("  q%-6g %5.1f%%", quantile,
                  100 * robust.estimate.rejected_frames.size() / n);
    }
    std::printf("\n");
  }
}

}  // namespace
}  // namespace ciscal

int main(int argc, char** argv) {
  return ciscal::AppMainFlagsOnly(
      argc, argv,
      "Post RMSE of the robust estimator per loss and rejection quantile "
      "against least squares on the true inliers and scikit-surgery's "
      "RANSAC.\n"
      "Usage: robust_choice [--trials=100] [--seed=5000] "
      "[--losses=cauchy,...] [--quantiles=0.95,...] [--real=DIR]",
      [] {
        using namespace ciscal;
        CheckFlagRange("trials", FLAGS_trials, 1, 1e6);
        const std::vector<std::string> losses = SplitAndTrim(FLAGS_losses, ',');
        for (const std::string& loss : losses) ParseLossType(loss);
        const std::vector<double> quantiles = ParseQuantiles(FLAGS_quantiles);
        const std::vector<Scenario> scenarios = {
            {"Gaussian noise", 12, 0.0, 0.5},
            {"28% slipped frames", 40, 0.28, 0.25},
            {"28% slipped frames, slips near the noise", 200, 0.28, 1.0},
        };
        for (const auto& scenario : scenarios) {
          RunScenario(scenario, losses, quantiles);
        }
        if (!FLAGS_real.empty()) RunReal(FLAGS_real, losses, quantiles);
        return 0;
      });
}
