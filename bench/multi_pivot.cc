// multi_pivot: landmark digitizing. On seeded synthetic
// multi-pivot recordings (ciscal/sim/synthetic_multi_pivot.h; trial i draws
// from TrialRng(seed, i)), the joint tip of every episode
// (ciscal/solvers/digitization/landmark_digitization.h) against calibrating the
// tip from one episode with the robust default (the registry's robust_pose on
// the episode's frames): the episode a user would pick (smallest claimed 95%
// radius), the one that happens to lie closest to the truth (an oracle no
// user has), and any episode (RMSE over all of them). Also: how often every
// episode and post was found, and the 95% coverage of the joint tip and
// posts. Then the same for the marker model
// (ciscal/solvers/digitization/multi_pivot_markers.h: the joint tip from the
// markers) against the single-post robust marker model (robust_markers) on one
// episode's markers.

#include <gflags/gflags.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "apps/app_main.h"
#include "bench/parallel_for.h"
#include "ciscal/core/error.h"
#include "ciscal/sim/random.h"
#include "ciscal/sim/synthetic_multi_pivot.h"
#include "ciscal/solvers/digitization/landmark_digitization.h"
#include "ciscal/solvers/methods/pivot_methods.h"
#include "ciscal/solvers/registration/registration.h"
#include "ciscal/solvers/uncertainty/tracker_error_model.h"

DEFINE_int32(trials, 200, "Trials per scenario.");
DEFINE_uint64(seed, 1313, "Base seed; trial i uses TrialRng(seed, i).");
DEFINE_int32(threads, 2, "Worker threads (results do not depend on it).");

namespace ciscal {
namespace {

struct Scenario {
  const char* name;
  MultiPivotScenario scenario;
};

std::vector<Scenario> Scenarios() {
  MultiPivotScenario clean;
  clean.still_probability = 0.0;
  clean.slip_probability = 0.0;
  MultiPivotScenario done_when;  // the issue's: pauses, slips, 10%, revisit
  done_when.revisit_first = true;
  done_when.slipped_fraction = 0.1;
  MultiPivotScenario noisy = done_when;
  noisy.noise_sigma_mm = 0.25;
  MultiPivotScenario long_tool = done_when;
  long_tool.tip_offset_mm = 400.0;
  // A new smooth tracker error field per session, which the estimate's
  // total region is told of (--tracker): does it cover over sessions?
  MultiPivotScenario field = done_when;
  field.field_accuracy_mm = 0.25;
  return {{"clean (4 posts)", clean},
          {"transits, pauses, slips, 10% slipped, revisit", done_when},
          {"the same, marker noise 0.25 mm", noisy},
          {"the same as the second, 400 mm tip", long_tool},
          {"the second + tracker field 0.25 mm, new each", field}};
}

struct Trial {
  bool found = false;                 // every episode and post
  double joint = 0.0, claimed = 0.0;  // tip error and sqrt(tr C), mm
  double picked = 0.0, oracle = 0.0;  // single-episode tip errors
  std::vector<double> any;            // every episode's
  bool tip_covered = false;
  int posts = 0, posts_covered = 0;
};

bool Covers(const PointUncertainty& u, const Vec3& error) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(u.covariance);
  const double axis = u.semi_axes_95_mm.maxCoeff();
  return error.dot(u.covariance.inverse() * error) <=
         axis * axis / eigen.eigenvalues().maxCoeff();
}

Trial RunTrial(const MultiPivotScenario& scenario, DigitizationModel model,
               uint64_t seed, int i) {
  Rng rng = TrialRng(seed, i);
  const MultiPivotRecording truth = GenerateMultiPivotRecording(scenario, &rng);
  std::vector<Rigid3> poses;
  for (const PointCloud& frame : truth.frames) {
    poses.push_back(Register(RegistrationMethod::kHorn, truth.geometry, frame));
  }
  DigitizationOptions options;
  options.episodes.frame_rate_hz = truth.rate_hz;
  options.model = model;
  // The field the recording has (none but in the last scenario).
  TrackerErrorModel tracker;
  tracker.accuracy_mm = scenario.field_accuracy_mm;
  tracker.correlation_length_mm = scenario.field_length_mm;
  options.solve.tracker = tracker;
  const bool markers = model == DigitizationModel::kMarkers;
  const LandmarkDigitization result = DigitizeLandmarks(
      poses, options, markers ? truth.frames : std::vector<PointCloud>());
  Trial trial;
  const MultiPivotEstimate& estimate = result.estimate;
  trial.found = result.segmentation.episodes.size() == truth.episodes.size() &&
                estimate.posts.size() == truth.posts.size();
  for (size_t j = 0; trial.found && j < truth.episodes.size(); ++j) {
    trial.found = result.post_of_episode[j] == truth.episodes[j].post;
  }
  trial.joint = (estimate.tip - truth.tip).norm();
  trial.claimed = std::sqrt(estimate.tip_uncertainty.covariance.trace());
  trial.tip_covered =
      Covers(estimate.tip_uncertainty, estimate.tip - truth.tip);
  if (trial.found) {
    for (size_t p = 0; p < truth.posts.size(); ++p) {
      ++trial.posts;
      trial.posts_covered += Covers(estimate.post_uncertainty[p],
                                    estimate.posts[p] - truth.posts[p]);
    }
  }
  PivotCalibrationOptions single;
  single.refine.loss.type = LossType::kArctan;
  single.robust.auto_scale = true;
  single.tracker = tracker;
  double best_radius = 1e300;
  trial.oracle = 1e300;
  for (const PivotEpisode& episode : result.segmentation.episodes) {
    const PivotEstimate one =
        CalibrateOneEpisode(poses, truth.frames, episode, model, single);
    const double error = (one.pivot.tip - truth.tip).norm();
    trial.any.push_back(error);
    trial.oracle = std::min(trial.oracle, error);
    if (Radius95(HeadlineTip(one)) < best_radius) {
      best_radius = Radius95(HeadlineTip(one));
      trial.picked = error;
    }
  }
  return trial;
}

double Rms(const std::vector<double>& values) {
  double sum = 0.0;
  for (double v : values) sum += v * v;
  return std::sqrt(sum / values.size());
}

// One row per scenario for `model`.
void PrintModel(DigitizationModel model) {
  std::printf("%-48s %7s %8s %8s %8s %8s %8s %7s %7s %7s\n", "scenario",
              "found", "joint", "claimed", "picked", "oracle", "any", "joint/p",
              "tip95", "post95");
  for (const Scenario& s : Scenarios()) {
    std::vector<Trial> trials(FLAGS_trials);
    ParallelFor(FLAGS_trials, FLAGS_threads, [&](int64_t i) {
      trials[i] = RunTrial(s.scenario, model, FLAGS_seed, static_cast<int>(i));
    });
    std::vector<double> joint, claimed, picked, oracle, any;
    int found = 0, tip_covered = 0, posts = 0, posts_covered = 0;
    for (const Trial& t : trials) {
      found += t.found;
      joint.push_back(t.joint);
      claimed.push_back(t.claimed);
      picked.push_back(t.picked);
      oracle.push_back(t.oracle);
      any.insert(any.end(), t.any.begin(), t.any.end());
      tip_covered += t.tip_covered;
      posts += t.posts;
      posts_covered += t.posts_covered;
    }
    std::printf(
        "%-48s %6.1f%% %8.4f %8.4f %8.4f %8.4f %8.4f %7.3f %6.1f%% %6.1f%%\n",
        s.name, 100.0 * found / FLAGS_trials, Rms(joint), Rms(claimed),
        Rms(picked), Rms(oracle), Rms(any), Rms(joint) / Rms(picked),
        100.0 * tip_covered / FLAGS_trials,
        posts > 0 ? 100.0 * posts_covered / posts : 0.0);
  }
}

int Run(const std::vector<std::string>& args) {
  if (!args.empty()) throw InputError("unexpected argument " + args[0]);
  CheckFlagRange("trials", FLAGS_trials, 1, 1e6);
  CheckFlagRange("threads", FLAGS_threads, 1, 256);
  std::printf(
      "multi-pivot tip RMSE (mm), seed %llu, trials %d per scenario (trial i: "
      "TrialRng(seed, i)); single episode = robust_pose on its frames\n",
      static_cast<unsigned long long>(FLAGS_seed), FLAGS_trials);
  for (DigitizationModel model :
       {DigitizationModel::kPose, DigitizationModel::kMarkers}) {
    if (model == DigitizationModel::kMarkers) {
      std::printf(
          "\nmarker model (pivot_app --pivots on the markers); single episode "
          "= robust_markers on its markers\n");
    }
    PrintModel(model);
  }
  return 0;
}

}  // namespace
}  // namespace ciscal

int main(int argc, char** argv) {
  return ciscal::AppMain(
      argc, argv,
      "Joint tip of a multi-pivot recording against one episode's, on seeded "
      "synthetic landmark-digitizing sessions.\n"
      "Usage: multi_pivot [--trials=200] [--seed=1313] [--threads=2]",
      ciscal::Run);
}
