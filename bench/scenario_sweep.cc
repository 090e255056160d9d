#include "bench/scenario_sweep.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <ostream>

#include "bench/accuracy_sweep.h"
#include "ciscal/core/error.h"
#include "ciscal/solvers/estimators/pivot_plus_rule.h"
#include "ciscal/solvers/estimators/pivot_robust.h"
#include "ciscal/solvers/estimators/pivot_sksurgery_ransac.h"
#include "ciscal/solvers/pivot/pivot_algebraic.h"
#include "ciscal/solvers/pivot/pivot_sphere.h"
#include "ciscal/solvers/registration/registration.h"
#include "ciscal/solvers/uncertainty/pivot_algebraic_uncertainty.h"
#include "ciscal/solvers/uncertainty/pivot_correlated_covariance.h"
#include "ciscal/solvers/uncertainty/pivot_honest_uncertainty.h"
#include "ciscal/solvers/uncertainty/tool_frame.h"

namespace ciscal {
namespace {

// What one method gave on one trial.
struct Outcome {
  bool failed = false;
  Vec3 post_error = Vec3::Zero();
  Vec3 tip_error = Vec3::Zero();
  bool has_uncertainty = false;
  bool post_covered = false, post_covered_iid = false;
  bool tip_covered = false, tip_covered_within = false;
  double effective_frames = 0.0;
  bool checked = false, weighting_rejected = false;  // robust_pose's check
};

// One recording as the methods see it.
struct Trial {
  const RealisticPivotRecording* truth;
  std::vector<Rigid3> poses;  // the tracker's: tool definition onto markers
  const TrackerErrorModel* tracker;
};

bool Inside(const PointUncertainty& u, double quantile, const Vec3& error) {
  return u.valid && MahalanobisSquared(u, error) <= quantile;
}

// Errors and coverage of an estimate with the honest uncertainty of the
// pose model fitted with `loss`.
Outcome Judge(const Trial& trial, const PivotEstimate& estimate,
              const LossOptions& loss) {
  const SyntheticPivot& rec = trial.truth->recording;
  Outcome out;
  out.post_error = estimate.pivot.post - rec.post;
  out.tip_error = estimate.pivot.tip - rec.tip;
  PivotEstimate on_trial = estimate;
  on_trial.poses = trial.poses;
  const HonestUncertainty honest =
      EstimateHonestUncertainty(on_trial, false, {}, loss, *trial.tracker);
  const CorrelatedPivotUncertainty& within = honest.within;
  const CorrelatedPivotUncertainty& total = honest.total;
  out.has_uncertainty = true;
  out.post_covered = Inside(total.post, total.quantile_95, out.post_error);
  out.post_covered_iid =
      Inside(estimate.post, kChiSquare3Dof95, out.post_error);
  out.tip_covered = Inside(total.tip, total.tip_quantile_95, out.tip_error);
  out.tip_covered_within =
      Inside(within.tip, within.tip_quantile_95, out.tip_error);
  out.effective_frames = within.effective_frames;
  return out;
}

Outcome FromPivot(const Trial& trial, const PivotResult& pivot) {
  Outcome out;
  out.post_error = pivot.post - trial.truth->recording.post;
  out.tip_error = pivot.tip - trial.truth->recording.tip;
  return out;
}

// The poses of the frames that did not slip or travel.
std::vector<Rigid3> TrueInliers(const Trial& t) {
  const std::vector<int>& out = t.truth->recording.outlier_frames;
  std::vector<Rigid3> inliers;
  for (size_t k = 0; k < t.poses.size(); ++k) {
    if (!std::binary_search(out.begin(), out.end(), static_cast<int>(k))) {
      inliers.push_back(t.poses[k]);
    }
  }
  return inliers;
}

// The robust default's options, told the tracker the trial models.
RobustPivotOptions Told(const Trial& t) {
  RobustPivotOptions options;
  options.tracker = *t.tracker;
  return options;
}

using MethodFunction = std::function<Outcome(const Trial&)>;

const std::vector<std::pair<std::string, MethodFunction>>& Methods() {
  static const std::vector<std::pair<std::string, MethodFunction>> methods = {
      {"sksurgery_ransac",
       [](const Trial& t) {
         return FromPivot(t, SolvePivotSksurgeryRansac(t.poses).pivot);
       }},
      {"plus_rule",  // PLUS's 3 sigma row rule
       [](const Trial& t) {
         return FromPivot(t, SolvePivotPlusRule(t.poses).pivot);
       }},
      {"sksurgery_sphere",  // on the tool origins, as scikit-surgery fits it
       [](const Trial& t) {
         std::vector<PointCloud> origins;
         for (const Rigid3& pose : t.poses) {
           origins.push_back(PointCloud(Eigen::Matrix3Xd(pose.translation())));
         }
         return FromPivot(t, SolvePivotSphere(origins, t.poses));
       }},
      {"algebraic",
       [](const Trial& t) {
         const PivotEstimate closed =
             AlgebraicPivotUncertainty(t.poses, SolvePivotAlgebraic(t.poses));
         return Judge(t, closed, LossOptions{});
       }},
      {"robust_pose",
       [](const Trial& t) {
         const RobustPivotEstimate robust =
             EstimatePivotRobustFromPoses(t.poses, Told(t));
         Outcome out = Judge(t, robust.estimate, robust.loss);
         out.checked = robust.estimate.metric_check.done;
         out.weighting_rejected = robust.estimate.metric_check.rejected;
         return out;
       }},
      // The joint marker model on the markers (what NDI
      // ToolTracker's per-marker columns allow), its tip mapped into the
      // tool definition's frame, as pivot_app does; no coverage judged.
      {"robust_markers",
       [](const Trial& t) {
         const SyntheticPivot& rec = t.truth->recording;
         const PivotEstimate e = EstimatePivotRobust(rec.frames).estimate;
         PivotResult pivot = e.pivot;
         pivot.tip = ModelToToolFrame(e.geometry, rec.geometry) * pivot.tip;
         return FromPivot(t, pivot);
       }},
      {"oracle",  // the default's weighted model, least squares on inliers
       [](const Trial& t) {
         RobustPivotOptions least_squares = Told(t);
         least_squares.loss = LossOptions{};
         least_squares.metric_check_level = 0.0;
         least_squares.refine.compute_covariance = false;
         return FromPivot(
             t, EstimatePivotRobustFromPoses(TrueInliers(t), least_squares)
                    .estimate.pivot);
       }},
      {"oracle_algebraic",  // the closed form on the true inliers
       [](const Trial& t) {
         return FromPivot(t, SolvePivotAlgebraic(TrueInliers(t)));
       }},
  };
  return methods;
}

}  // namespace

const std::vector<std::string>& ScenarioMethodNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> result;
    for (const auto& [name, f] : Methods()) result.push_back(name);
    return result;
  }();
  return names;
}

std::vector<ScenarioSpec> RealisticScenarios() {
  std::vector<ScenarioSpec> specs;
  RealisticPivotScenario base;  // 300 frames, 4 markers, 400 mm tip, 0.1 mm
  specs.push_back({"clean", base, {}, false});
  RealisticPivotScenario segments = base;
  segments.slipped_fraction = 0.2;
  specs.push_back({"segments", segments, {}, false});
  RealisticPivotScenario transit = base;
  transit.transit_frames = 20;
  transit.static_tail_frames = 60;
  specs.push_back({"transit_tail", transit, {}, false});
  RealisticPivotScenario correlated = base;
  correlated.orientation_error_deg = 0.1;
  specs.push_back({"correlated", correlated, {}, false});
  RealisticPivotScenario real_like = correlated;
  real_like.slipped_fraction = 0.2;
  real_like.transit_frames = 20;
  real_like.static_tail_frames = 60;
  specs.push_back({"real_like", real_like, {}, false});
  RealisticPivotScenario sessions = base;
  sessions.field_accuracy_mm = 0.25;
  TrackerErrorModel tracker;
  tracker.accuracy_mm = 0.25;
  specs.push_back({"sessions", sessions, tracker, true});
  return specs;
}

std::vector<ScenarioSpec> SelectScenarios(const std::string& names) {
  const std::vector<ScenarioSpec> all = RealisticScenarios();
  if (names == "all") return all;
  std::vector<ScenarioSpec> chosen;
  size_t pos = 0;
  while (pos <= names.size()) {
    const size_t comma = std::min(names.find(',', pos), names.size());
    const std::string name = names.substr(pos, comma - pos);
    const auto it =
        std::find_if(all.begin(), all.end(),
                     [&](const ScenarioSpec& s) { return s.name == name; });
    if (it == all.end()) {
      std::string valid;
      for (const ScenarioSpec& s : all) valid += " " + s.name;
      throw InputError("unknown scenario '" + name + "'; valid:" + valid);
    }
    chosen.push_back(*it);
    pos = comma + 1;
  }
  return chosen;
}

std::vector<ScenarioSummary> RunScenarioSweep(
    const ScenarioSweepConfig& config) {
  const auto& methods = Methods();
  const int num_methods = static_cast<int>(methods.size());
  const int num_scenarios = static_cast<int>(config.scenarios.size());
  const int64_t cells = static_cast<int64_t>(num_scenarios) * config.trials;
  std::vector<std::vector<Outcome>> outcomes(cells);
  std::vector<int> frame_counts(cells, 0);
  ParallelFor(cells, config.threads, [&](int64_t cell) {
    const ScenarioSpec& spec = config.scenarios[cell / config.trials];
    const int trial_index = static_cast<int>(cell % config.trials);
    RealisticPivotScenario scenario = spec.scenario;
    if (spec.same_tool) {
      Rng tool_rng(config.base_seed);
      scenario.geometry = RandomPoints(scenario.num_markers,
                                       scenario.marker_half_size_mm, &tool_rng);
    }
    Rng rng = TrialRng(config.base_seed, trial_index);
    const RealisticPivotRecording truth =
        GenerateRealisticPivotRecording(scenario, &rng);
    Trial trial{&truth, {}, &spec.tracker};
    for (const PointCloud& frame : truth.recording.frames) {
      trial.poses.push_back(
          Register(RegistrationMethod::kHorn, truth.recording.geometry, frame));
    }
    frame_counts[cell] = static_cast<int>(trial.poses.size());
    for (const auto& [name, solve] : methods) {
      Outcome outcome;
      try {
        outcome = solve(trial);
      } catch (const InputError&) {
        outcome.failed = true;
      }
      outcomes[cell].push_back(outcome);
    }
  });

  std::vector<ScenarioSummary> rows;
  for (int s = 0; s < num_scenarios; ++s) {
    for (int m = 0; m < num_methods; ++m) {
      ScenarioSummary row;
      row.scenario = config.scenarios[s].name;
      row.method = methods[m].first;
      double post2 = 0.0, tip2 = 0.0, neff = 0.0, frames = 0.0;
      int covered = 0, covered_iid = 0, tip_covered = 0, tip_within = 0;
      int checked = 0, rejected = 0;
      bool has_uncertainty = false;
      for (int t = 0; t < config.trials; ++t) {
        const int64_t cell = static_cast<int64_t>(s) * config.trials + t;
        const Outcome& o = outcomes[cell][m];
        ++row.trials;
        if (o.failed) {
          ++row.failures;
          continue;
        }
        post2 += o.post_error.squaredNorm();
        tip2 += o.tip_error.squaredNorm();
        covered += o.post_covered;
        covered_iid += o.post_covered_iid;
        tip_covered += o.tip_covered;
        tip_within += o.tip_covered_within;
        neff += o.effective_frames;
        checked += o.checked;
        rejected += o.weighting_rejected;
        frames += frame_counts[cell];
        has_uncertainty = o.has_uncertainty;
      }
      const int n = row.trials - row.failures;
      row.post_rmse_mm = n > 0 ? std::sqrt(post2 / n) : NAN;
      row.tip_rmse_mm = n > 0 ? std::sqrt(tip2 / n) : NAN;
      const double nan = NAN;
      row.post_cover_honest = has_uncertainty ? covered / double(n) : nan;
      row.post_cover_iid = has_uncertainty ? covered_iid / double(n) : nan;
      row.tip_cover_total = has_uncertainty ? tip_covered / double(n) : nan;
      row.tip_cover_within = has_uncertainty ? tip_within / double(n) : nan;
      row.mean_effective_frames = has_uncertainty ? neff / n : nan;
      row.mean_frames = n > 0 ? frames / n : nan;
      row.weighting_rejected = checked > 0 ? rejected / double(checked) : nan;
      rows.push_back(row);
    }
  }
  return rows;
}

namespace {

double OracleRmse(const std::vector<ScenarioSummary>& rows,
                  const std::string& scenario) {
  for (const ScenarioSummary& r : rows) {
    if (r.scenario == scenario && r.method == "oracle") return r.post_rmse_mm;
  }
  return NAN;
}

}  // namespace

void WriteScenarioCsv(const std::vector<ScenarioSummary>& rows,
                      std::ostream& out) {
  out << "scenario,method,trials,failures,post_rmse_mm,tip_rmse_mm,"
         "post_ratio_to_oracle,post_cover_honest,post_cover_iid,"
         "tip_cover_total,tip_cover_within,mean_effective_frames,"
         "mean_frames,weighting_rejected\n";
  char line[512];
  for (const ScenarioSummary& r : rows) {
    std::snprintf(line, sizeof(line),
                  "%s,%s,%d,%d,%.6g,%.6g,%.6g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,"
                  "%.4g\n",
                  r.scenario.c_str(), r.method.c_str(), r.trials, r.failures,
                  r.post_rmse_mm, r.tip_rmse_mm,
                  r.post_rmse_mm / OracleRmse(rows, r.scenario),
                  r.post_cover_honest, r.post_cover_iid, r.tip_cover_total,
                  r.tip_cover_within, r.mean_effective_frames, r.mean_frames,
                  r.weighting_rejected);
    out << line;
  }
}

void PrintScenarioTable(const std::vector<ScenarioSummary>& rows,
                        std::ostream& out) {
  char line[512];
  std::snprintf(line, sizeof(line),
                "%-13s %-17s %5s %9s %8s %7s %8s %8s %8s %8s %6s %8s\n",
                "scenario", "method", "fail", "post RMSE", "/oracle",
                "tip RMSE", "cover", "iid", "tip tot", "tip in", "Neff",
                "isotrop");
  out << line;
  for (const ScenarioSummary& r : rows) {
    auto percent = [](double v) {
      char buffer[16];
      if (std::isnan(v)) return std::string("-");
      std::snprintf(buffer, sizeof(buffer), "%.1f%%", 100.0 * v);
      return std::string(buffer);
    };
    std::snprintf(
        line, sizeof(line),
        "%-13s %-17s %5d %9.4f %8.3f %7.4f %8s %8s %8s %8s %6.1f "
        "%8s\n",
        r.scenario.c_str(), r.method.c_str(), r.failures, r.post_rmse_mm,
        r.post_rmse_mm / OracleRmse(rows, r.scenario), r.tip_rmse_mm,
        percent(r.post_cover_honest).c_str(), percent(r.post_cover_iid).c_str(),
        percent(r.tip_cover_total).c_str(), percent(r.tip_cover_within).c_str(),
        r.mean_effective_frames, percent(r.weighting_rejected).c_str());
    out << line;
  }
}

}  // namespace ciscal
