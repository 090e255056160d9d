#include "bench/pa2_sweep.h"

#include <glog/logging.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <ostream>

#include "ciscal/core/error.h"
#include "ciscal/core/pa2_io.h"
#include "ciscal/core/string_util.h"
#include "ciscal/pa2/pa2_error_budget.h"
#include "ciscal/pa2/pa2_pipeline.h"
#include "ciscal/solvers/distortion/bernstein_distortion.h"

namespace ciscal {
namespace {

// The pipeline's variants; the last is the default, which gets the budget.
constexpr std::array<const char*, 4> kMethods = {"course_recipe", "algebraic",
                                                 "averaged", "markers"};
constexpr size_t kDefault = kMethods.size() - 1;

Pa2Options MethodOptions(size_t m) {
  if (m == 0) return CourseRecipeOptions(Pa2Options{});
  Pa2Options options;
  options.pivot_method = kMethods[m];
  return options;
}

// One data set's outcome, kept unrounded so that sums in trial order are
// exact whatever thread ran the trial.
struct SetResult {
  // Per method: |tip - truth| per navigation point; empty: refused.
  std::array<std::vector<double>, kMethods.size()> errors;
  std::vector<double> radii;  // the default method's 95% radii (all sources)
  std::vector<double> baseline_errors;  // the course's output2, when given
};

std::vector<double> PointDistances(const PointCloud& a, const PointCloud& b) {
  CHECK_EQ(a.size(), b.size());
  std::vector<double> d;
  for (int i = 0; i < a.size(); ++i) {
    d.push_back((a.point(i) - b.point(i)).norm());
  }
  return d;
}

SetResult EvaluateSet(const Pa2Input& input, const PointCloud& truth_in_ct,
                      int budget_trials, uint64_t seed) {
  SetResult result;
  for (size_t m = 0; m < kMethods.size(); ++m) {
    const Pa2Options options = MethodOptions(m);
    try {
      const Pa2Result run = RunPa2(input, options);
      result.errors[m] = PointDistances(run.navigation.tips_in_ct, truth_in_ct);
      if (m == kDefault) {
        ErrorBudgetOptions budget;
        budget.trials = budget_trials;
        budget.seed = seed;
        for (const PointBudget& point :
             PredictNavigationError(input, options, run, budget).points) {
          result.radii.push_back(
              point.radius_95_mm[static_cast<int>(ErrorSource::kAll)]);
        }
      }
    } catch (const InputError&) {
      result.errors[m].clear();
    }
  }
  return result;
}

Pa2Input InputOf(const Pa2Dataset& data) {
  Pa2Input input;
  input.pa1.calbody = data.pa1.calbody;
  input.pa1.calreadings = data.pa1.calreadings;
  input.pa1.empivot = data.pa1.empivot;
  input.pa1.optpivot = data.pa1.optpivot;
  input.ct_fiducials = data.ct_fiducials;
  input.em_fiducials = data.em_fiducials;
  input.em_nav = data.em_nav;
  return input;
}

SetResult RunTrial(const Pa2SweepConfig& config, double strength, double sigma,
                   int trial) {
  Rng rng = TrialRng(config.base_seed, trial);
  Pa2Scenario scenario = config.scenario;
  scenario.pa1.em_noise_mm = 0.0;  // DistortPa2EmMeasurements adds it after
  Pa2Dataset data = GeneratePa2Dataset(scenario, &rng);
  const Box3 volume = BoundingBox(data.pa1.truth.c_expected);
  const PolynomialDistortion distortion =
      RandomPolynomialDistortion((volume.min + volume.max) / 2.0,
                                 (volume.max - volume.min).maxCoeff() / 2.0,
                                 config.distortion_degree, strength, &rng);
  DistortPa2EmMeasurements(distortion, sigma, &rng, &data);
  // The budget's own seed, drawn from this trial's engine.
  const uint64_t budget_seed = rng();
  return EvaluateSet(InputOf(data), data.output2, config.budget_trials,
                     budget_seed);
}

double Max(const std::vector<double>& v) {
  return *std::max_element(v.begin(), v.end());
}

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2.0;
}

// Rows of one cell from its sets' results; `baseline(r)` is the worst-point
// error each ratio divides by.
template <typename Baseline>
void Summarise(const std::vector<const SetResult*>& sets,
               const std::string& source, double strength, double sigma,
               const Baseline& baseline, std::vector<Pa2Summary>* rows) {
  for (size_t m = 0; m < kMethods.size(); ++m) {
    Pa2Summary row;
    row.source = source;
    row.method = kMethods[m];
    row.strength_mm = strength;
    row.sigma_mm = sigma;
    row.trials = static_cast<int>(sets.size());
    double worst_sum = 0.0, ratio_sum = 0.0, e2 = 0.0;
    int points = 0, ratios = 0;
    std::vector<double> errors, radii;
    int inside = 0;
    for (const SetResult* set : sets) {
      const std::vector<double>& e = set->errors[m];
      if (e.empty()) {
        ++row.failures;
        continue;
      }
      const double worst = Max(e);
      worst_sum += worst;
      for (double d : e) e2 += d * d;
      points += static_cast<int>(e.size());
      const double base = baseline(*set);
      if (std::isfinite(base) && base > 0.0) {
        ratio_sum += worst / base;
        row.worst_ratio_max = std::max(row.worst_ratio_max, worst / base);
        ++ratios;
      }
      if (m == kDefault) {
        for (size_t i = 0; i < e.size(); ++i) {
          inside += e[i] <= set->radii[i];
          errors.push_back(e[i]);
          radii.push_back(set->radii[i]);
        }
      }
    }
    const int ok = row.trials - row.failures;
    row.worst_mean_mm = ok > 0 ? worst_sum / ok : NAN;
    row.rms_mm = points > 0 ? std::sqrt(e2 / points) : NAN;
    row.worst_ratio_mean = ratios > 0 ? ratio_sum / ratios : NAN;
    if (ratios == 0) row.worst_ratio_max = NAN;
    row.coverage =
        errors.empty() ? NAN : static_cast<double>(inside) / errors.size();
    row.median_radius_mm = Median(radii);
    row.median_error_mm = Median(errors);
    rows->push_back(row);
  }
}

// Refuses a bad trial count before any set runs (inside a trial it would
// count as the method's failure).
void CheckBudgetTrials(int trials) {
  ErrorBudgetOptions budget;
  budget.trials = trials;
  budget.Validate();
}

std::string SetName(const std::string& root) {
  const size_t slash = root.find_last_of('/');
  return slash == std::string::npos ? root : root.substr(slash + 1);
}

}  // namespace

Pa2Scenario Pa2SweepScenario() {
  Pa2Scenario scenario;
  scenario.pa1.num_cal_frames = 27;
  scenario.num_nav_frames = 8;
  return scenario;
}

std::vector<std::string> Pa2SweepMethods() {
  return {kMethods.begin(), kMethods.end()};
}

std::vector<Pa2Summary> RunPa2Sweep(const Pa2SweepConfig& config,
                                    const ProgressCallback& progress) {
  CheckBudgetTrials(config.budget_trials);
  const size_t num_sigmas = config.sigmas_mm.size();
  const size_t num_cells = config.strengths_mm.size() * num_sigmas;
  const int64_t trials = config.trials;
  const std::vector<SetResult> results =
      RunCellTrials<SetResult>(config, RunTrial, progress);
  std::vector<Pa2Summary> rows;
  for (size_t cell = 0; cell < num_cells; ++cell) {
    std::vector<const SetResult*> sets;
    for (int64_t t = 0; t < trials; ++t) {
      sets.push_back(&results[cell * trials + t]);
    }
    Summarise(
        sets, "synthetic", config.strengths_mm[cell / num_sigmas],
        config.sigmas_mm[cell % num_sigmas],
        [](const SetResult& r) {
          return r.errors[0].empty() ? NAN : Max(r.errors[0]);
        },
        &rows);
  }
  return rows;
}

std::vector<Pa2Summary> RunPa2CourseSets(const std::vector<std::string>& roots,
                                         int budget_trials, uint64_t seed,
                                         int threads) {
  CheckBudgetTrials(budget_trials);
  std::vector<SetResult> results(roots.size());
  ParallelFor(roots.size(), threads, [&](int64_t i) {
    const Pa2Input input = ReadPa2Input(roots[i]);
    const PointCloud truth = [&] {
      const Auxiliary2 aux = ReadAuxiliary2(roots[i] + "-auxilliary2.txt");
      Eigen::Matrix3Xd points(3, aux.nav.size());
      for (size_t k = 0; k < aux.nav.size(); ++k) {
        points.col(k) = aux.nav[k].tip_in_ct;
      }
      return PointCloud(points);
    }();
    results[i] = EvaluateSet(input, truth, budget_trials, seed);
    results[i].baseline_errors =
        PointDistances(ReadOutput2(roots[i] + "-output2.txt"), truth);
  });
  std::vector<Pa2Summary> rows;
  for (size_t i = 0; i < roots.size(); ++i) {
    const SetResult& r = results[i];
    Pa2Summary course;
    course.source = SetName(roots[i]);
    course.method = "course_output2";
    course.strength_mm = course.sigma_mm = NAN;
    course.trials = 1;
    course.worst_mean_mm = Max(r.baseline_errors);
    double e2 = 0.0;
    for (double d : r.baseline_errors) e2 += d * d;
    course.rms_mm = std::sqrt(e2 / r.baseline_errors.size());
    course.worst_ratio_mean = course.worst_ratio_max =
        course.worst_mean_mm > 0.0 ? 1.0 : NAN;
    course.coverage = course.median_radius_mm = course.median_error_mm = NAN;
    rows.push_back(course);
    Summarise(
        {&r}, course.source, NAN, NAN,
        [](const SetResult& set) { return Max(set.baseline_errors); }, &rows);
  }
  return rows;
}

namespace {

std::string RowText(const char* format, const Pa2Summary& r) {
  return StringPrintf(format, r.source.c_str(), r.method.c_str(), r.strength_mm,
                      r.sigma_mm, r.trials, r.failures, r.worst_mean_mm,
                      r.rms_mm, r.worst_ratio_mean, r.worst_ratio_max,
                      r.coverage, r.median_radius_mm, r.median_error_mm);
}

}  // namespace

void WritePa2Csv(const std::vector<Pa2Summary>& rows, std::ostream& out) {
  out << "source,method,strength_mm,sigma_mm,trials,failures,worst_mean_mm,"
         "rms_mm,worst_ratio_mean,worst_ratio_max,coverage,median_radius_mm,"
         "median_error_mm\n";
  for (const Pa2Summary& r : rows) {
    out << RowText("%s,%s,%g,%g,%d,%d,%.6g,%.6g,%.4g,%.4g,%.4g,%.6g,%.6g\n", r);
  }
}

void PrintPa2Table(const std::vector<Pa2Summary>& rows, std::ostream& out) {
  out << StringPrintf(
      "%-14s %-15s %8s %6s %6s %4s %9s %9s %7s %7s %8s %8s %8s\n", "source",
      "method", "strength", "sigma", "trials", "fail", "worst", "RMS", "ratio",
      "max", "coverage", "med rad", "med err");
  for (const Pa2Summary& r : rows) {
    out << RowText(
        "%-14s %-15s %8.2f %6.3f %6d %4d %9.4f %9.4f %7.3f %7.3f %8.3f "
        "%8.4f %8.4f\n",
        r);
  }
  out << "(mm; worst: mean over the trials of the worst navigation point's "
         "error against the truth; ratio: its ratio to the course's recipe "
         "(synthetic) or the course's output2 (course sets), mean and max; "
         "coverage: share of points inside their 95% radius)\n";
}

}  // namespace ciscal
