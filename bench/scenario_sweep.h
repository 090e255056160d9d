#ifndef CISCAL_BENCH_SCENARIO_SWEEP_H_
#define CISCAL_BENCH_SCENARIO_SWEEP_H_

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "ciscal/sim/synthetic_realistic.h"
#include "ciscal/solvers/uncertainty/tracker_error_model.h"

namespace ciscal {

// Accuracy and honesty of the pivot methods on recordings that look like
// real ones (ciscal/sim/synthetic_realistic.h), peers beside ciscal's methods
// in the same run. The tracker reports poses: its tool definition (the true
// marker geometry) registered onto the measured markers, as NDI's software
// does, so every method's tip is in the true probe frame.
struct ScenarioSpec {
  std::string name;
  RealisticPivotScenario scenario;
  // The tracker error the estimates are told about (accuracy 0: none; the
  // sessions scenario simulates and models 0.25 mm).
  TrackerErrorModel tracker;
  // Repeated sessions of one tool: every trial uses the same marker
  // geometry (drawn from the base seed) and a new tracker error field.
  bool same_tool = false;
};

// clean, segments, transit_tail, correlated, real_like, sessions (see the
// README of bench/results for what each holds).
std::vector<ScenarioSpec> RealisticScenarios();

// "all" or comma-separated scenario names; InputError on an unknown one.
std::vector<ScenarioSpec> SelectScenarios(const std::string& names);

// The methods, in a fixed order: peers (sksurgery_ransac: scikit-surgery's
// RANSAC with its defaults; plus_rule: PLUS's 3 sigma row rule; sphere: a
// sphere fitted to the tool origins, as scikit-surgery does), ciscal's
// closed form (algebraic), its robust default on the poses (robust_pose),
// and two bounds with the inliers known: oracle, the default's weighted
// model by least squares on the true inlier frames, and oracle_algebraic,
// the closed form on them.
const std::vector<std::string>& ScenarioMethodNames();

struct ScenarioSweepConfig {
  std::vector<ScenarioSpec> scenarios;
  int trials = 200;
  uint64_t base_seed = 1;  // trial i of every scenario: TrialRng(seed, i)
  int threads = 1;
};

// One scenario x method, over the trials that did not fail.
struct ScenarioSummary {
  std::string scenario;
  std::string method;
  int trials = 0;
  int failures = 0;  // InputError (e.g. RANSAC found no consensus)
  double post_rmse_mm = 0.0;
  double tip_rmse_mm = 0.0;
  // Shares of trials whose 95% region held the truth; NAN for methods
  // without an uncertainty (the peers, the oracle).
  double post_cover_honest = 0.0;  // total, correlation-aware
  double post_cover_iid = 0.0;     // the independent-noise one
  double tip_cover_total = 0.0;
  double tip_cover_within = 0.0;  // the correlation-aware part alone
  double mean_effective_frames = 0.0;
  double mean_frames = 0.0;
  // robust_pose: the share of trials whose check rejected the tool-frame
  // weighting (the isotropic fit reported); NAN for the other methods.
  double weighting_rejected = 0.0;
};

std::vector<ScenarioSummary> RunScenarioSweep(
    const ScenarioSweepConfig& config);

// CSV: scenario,method,trials,failures,post_rmse_mm,tip_rmse_mm,
// post_ratio_to_oracle,post_cover_honest,post_cover_iid,tip_cover_total,
// tip_cover_within,mean_effective_frames,mean_frames,weighting_rejected.
void WriteScenarioCsv(const std::vector<ScenarioSummary>& rows,
                      std::ostream& out);
void PrintScenarioTable(const std::vector<ScenarioSummary>& rows,
                        std::ostream& out);

}  // namespace ciscal

#endif  // CISCAL_BENCH_SCENARIO_SWEEP_H_
