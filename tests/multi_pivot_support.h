#ifndef CISCAL_TESTS_MULTI_PIVOT_SUPPORT_H_
#define CISCAL_TESTS_MULTI_PIVOT_SUPPORT_H_

// What the multi-pivot tests of both models share.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "ciscal/sim/random.h"
#include "ciscal/sim/synthetic_multi_pivot.h"
#include "ciscal/solvers/digitization/landmark_digitization.h"
#include "ciscal/solvers/methods/pivot_methods.h"
#include "ciscal/solvers/registration/point_uncertainty.h"
#include "ciscal/solvers/registration/registration.h"

namespace ciscal {

// The scenario: transits, pauses, short slips, 10% slipped frames,
// a revisit of the first post.
inline MultiPivotScenario DoneWhenScenario() {
  MultiPivotScenario s;
  s.num_posts = 4;
  s.revisit_first = true;
  s.slipped_fraction = 0.1;
  return s;
}

// Poses as a tracker reports them: the tool definition registered to the
// measured markers (so the tip is in the truth's tool frame).
inline std::vector<Rigid3> TrackerPoses(const MultiPivotRecording& recording) {
  std::vector<Rigid3> poses;
  for (const PointCloud& frame : recording.frames) {
    poses.push_back(
        Register(RegistrationMethod::kHorn, recording.geometry, frame));
  }
  return poses;
}

inline DigitizationOptions OptionsFor(const MultiPivotRecording& recording) {
  DigitizationOptions options;
  options.episodes.frame_rate_hz = recording.rate_hz;
  return options;
}

// Inside the 95% ellipsoid: (x - truth)^T C^-1 (x - truth) at most the
// quantile its semi-axes were drawn at.
inline bool Covers(const PointUncertainty& u, const Vec3& error) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(u.covariance);
  const double axis = u.semi_axes_95_mm.maxCoeff();
  const double quantile = axis * axis / eigen.eigenvalues().maxCoeff();
  return error.dot(u.covariance.inverse() * error) <= quantile;
}

inline LandmarkDigitization Digitize(const MultiPivotRecording& recording,
                                     DigitizationModel model) {
  DigitizationOptions options = OptionsFor(recording);
  options.model = model;
  return DigitizeLandmarks(TrackerPoses(recording), options,
                           model == DigitizationModel::kMarkers
                               ? recording.frames
                               : std::vector<PointCloud>());
}

// The tip RMSEs of the comparison over trials TrialRng(seed, i):
// the joint tip, the RMS of its claimed sigma, and the robust default of
// the model (robust_pose, robust_markers) on one found episode: the one of
// smallest claimed 95% radius (best) and the one closest to the truth
// (oracle).
struct TipComparison {
  double joint = 0.0, bound = 0.0, best = 0.0, oracle = 0.0;
};

inline TipComparison CompareWithSingleEpisodes(int trials, uint64_t seed,
                                               DigitizationModel model) {
  PivotCalibrationOptions single;
  single.refine.loss.type = LossType::kArctan;
  single.robust.auto_scale = true;
  double joint_se = 0.0, claimed = 0.0, best_se = 0.0, oracle_se = 0.0;
  for (int trial = 0; trial < trials; ++trial) {
    Rng rng = TrialRng(seed, trial);
    const MultiPivotRecording truth =
        GenerateMultiPivotRecording(DoneWhenScenario(), &rng);
    const std::vector<Rigid3> poses = TrackerPoses(truth);
    const LandmarkDigitization result = Digitize(truth, model);
    joint_se += (result.estimate.tip - truth.tip).squaredNorm();
    claimed += result.estimate.tip_uncertainty.covariance.trace();
    double best_radius = 1e300, best_error = 0.0, oracle = 1e300;
    for (const PivotEpisode& episode : result.segmentation.episodes) {
      const PivotEstimate one =
          CalibrateOneEpisode(poses, truth.frames, episode, model, single);
      const double error = (one.pivot.tip - truth.tip).norm();
      oracle = std::min(oracle, error);
      if (Radius95(HeadlineTip(one)) < best_radius) {
        best_radius = Radius95(HeadlineTip(one));
        best_error = error;
      }
    }
    best_se += best_error * best_error;
    oracle_se += oracle * oracle;
  }
  TipComparison c;
  c.joint = std::sqrt(joint_se / trials);
  c.bound = std::sqrt(claimed / trials);
  c.best = std::sqrt(best_se / trials);
  c.oracle = std::sqrt(oracle_se / trials);
  return c;
}

// The share of trials TrialRng(seed, i) whose 95% regions hold the true tip
// and the true posts; every episode must be found and put on its post (a
// trial that fails that is a test failure and not counted).
struct Coverage {
  double tip = 0.0, post = 0.0;
  int posts = 0;
};

inline Coverage MeasureCoverage(int trials, uint64_t seed,
                                DigitizationModel model) {
  int tip_covered = 0, post_covered = 0, counted = 0;
  Coverage coverage;
  for (int trial = 0; trial < trials; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    Rng rng = TrialRng(seed, trial);
    const MultiPivotRecording truth =
        GenerateMultiPivotRecording(DoneWhenScenario(), &rng);
    const LandmarkDigitization result = Digitize(truth, model);
    const bool found =
        result.segmentation.episodes.size() == truth.episodes.size() &&
        result.estimate.posts.size() == truth.posts.size();
    EXPECT_TRUE(found);
    if (!found) continue;
    for (size_t j = 0; j < truth.episodes.size(); ++j) {
      EXPECT_EQ(result.post_of_episode[j], truth.episodes[j].post);
    }
    ++counted;
    tip_covered += Covers(result.estimate.tip_uncertainty,
                          result.estimate.tip - truth.tip);
    for (size_t p = 0; p < truth.posts.size(); ++p) {
      post_covered += Covers(result.estimate.post_uncertainty[p],
                             result.estimate.posts[p] - truth.posts[p]);
      ++coverage.posts;
    }
  }
  coverage.tip = static_cast<double>(tip_covered) / std::max(1, counted);
  coverage.post =
      static_cast<double>(post_covered) / std::max(1, coverage.posts);
  return coverage;
}

// The Done-when on `trials` recordings TrialRng(seed, i) of its
// scenario, printed after `label`: the joint tip's RMSE at or below the
// best single episode's and within 1.2 times its claimed RMS.
inline void ExpectJointTipBeatsTheBestSingleEpisode(int trials, uint64_t seed,
                                                    DigitizationModel model,
                                                    const char* label) {
  const TipComparison c = CompareWithSingleEpisodes(trials, seed, model);
  std::printf(
      "%stip RMSE over %d trials (seeds TrialRng(%llu, i)): joint %.4f mm "
      "(claimed RMS %.4f mm), best single episode %.4f mm, the single "
      "episode closest to the truth (an oracle) %.4f mm\n",
      label, trials, static_cast<unsigned long long>(seed), c.joint, c.bound,
      c.best, c.oracle);
  EXPECT_LE(c.joint, c.best);
  EXPECT_LE(c.joint, 1.2 * c.bound);
}

// And the 95% coverage of the tip and of every post in 90-98%.
inline void ExpectRegionsCover(int trials, uint64_t seed,
                               DigitizationModel model, const char* label) {
  const Coverage c = MeasureCoverage(trials, seed, model);
  std::printf(
      "%s95%% coverage over %d trials (seeds TrialRng(%llu, i)): tip %.1f%%, "
      "posts %.1f%% of %d\n",
      label, trials, static_cast<unsigned long long>(seed), 100.0 * c.tip,
      100.0 * c.post, c.posts);
  EXPECT_GE(c.tip, 0.90);
  EXPECT_LE(c.tip, 0.98);
  EXPECT_GE(c.post, 0.90);
  EXPECT_LE(c.post, 0.98);
}

}  // namespace ciscal

#endif  // CISCAL_TESTS_MULTI_PIVOT_SUPPORT_H_
