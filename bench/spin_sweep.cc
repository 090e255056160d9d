#include "bench/spin_sweep.h"

#include <cmath>
#include <vector>

#include "bench/parallel_for.h"
#include "ciscal/core/error.h"
#include "ciscal/sim/random.h"
#include "ciscal/solvers/spin/spin_axis_plus.h"

namespace ciscal {
namespace {

struct PeerError {
  double error_deg = 0.0;
  bool refused = false;
};

// PLUS's closed form fails where neighbouring frames differ by less than
// the noise: its axis then fails the tilt check.
void PlusError(const std::vector<Rigid3>& poses, const SpinOptions& options,
               double threshold_deg, const Vec3& truth, PeerError* out) {
  try {
    out->error_deg = AxisAngleDeg(
        EstimateSpinAxisPlus(poses, options, threshold_deg).axis, truth);
  } catch (const InputError&) {
    out->refused = true;
  }
}

// The RMS of the errors the peer gave and how many trials it refused.
void Summarise(const std::vector<PeerError>& errors, double* rms,
               int* refused) {
  double sum = 0.0;
  for (const PeerError& e : errors) {
    *refused += e.refused;
    if (!e.refused) sum += e.error_deg * e.error_deg;
  }
  const int n = static_cast<int>(errors.size()) - *refused;
  *rms = n > 0 ? std::sqrt(sum / n) : std::nan("");
}

struct Trial {
  bool inside_independent = false, inside_correlated = false,
       inside_headline = false;
  double error_deg = 0.0, radius_95_deg = 0.0, effective_frames = 0.0;
  PeerError plus, slicer;
};

bool Inside(const AxisUncertainty& u, const Vec3& axis, const Vec3& truth) {
  return AxisMahalanobisSquared(u, axis, truth) <= u.quantile_95;
}

}  // namespace

SpinSweepResult RunSpinSweep(const SpinScenario& scenario,
                             const SpinAxisOptions& options, int trials,
                             uint64_t seed, int threads) {
  std::vector<Trial> results(trials);
  ParallelFor(trials, threads, [&](int64_t i) {
    Rng rng = TrialRng(seed, static_cast<int>(i));
    const SpinRecording recording = GenerateSpinRecording(scenario, &rng);
    const SpinAxisEstimate estimate =
        EstimateSpinAxis(recording.poses, options);
    const Vec3& truth = recording.shaft_axis;
    Trial& t = results[i];
    t.inside_independent = Inside(estimate.independent, estimate.axis, truth);
    t.inside_correlated = Inside(estimate.correlated, estimate.axis, truth);
    t.inside_headline = Inside(estimate.headline, estimate.axis, truth);
    t.error_deg = AxisAngleDeg(estimate.axis, truth);
    // PLUS's closed form fails where neighbouring frames differ by less
    // than the noise: its axis then fails the tilt check.
    PlusError(recording.poses, options.spin, 0.0, truth, &t.plus);
    PlusError(recording.poses, options.spin, 5.0, truth, &t.slicer);
    t.radius_95_deg = estimate.headline.radius_95_deg;
    t.effective_frames = estimate.effective_frames;
  });
  SpinSweepResult out;
  out.trials = trials;
  for (const Trial& t : results) {
    out.coverage_independent += t.inside_independent;
    out.coverage_correlated += t.inside_correlated;
    out.coverage_headline += t.inside_headline;
    out.rms_error_deg += t.error_deg * t.error_deg;
    out.mean_radius_95_deg += t.radius_95_deg;
    out.mean_effective_frames += t.effective_frames;
  }
  const double n = trials;
  out.coverage_independent /= n;
  out.coverage_correlated /= n;
  out.coverage_headline /= n;
  out.rms_error_deg = std::sqrt(out.rms_error_deg / n);
  std::vector<PeerError> plus, slicer;
  for (const Trial& t : results) {
    plus.push_back(t.plus);
    slicer.push_back(t.slicer);
  }
  Summarise(plus, &out.plus_rms_error_deg, &out.plus_refused);
  Summarise(slicer, &out.slicer_rms_error_deg, &out.slicer_refused);
  out.mean_radius_95_deg /= n;
  out.mean_effective_frames /= n;
  return out;
}

}  // namespace ciscal
