#include "bench/distortion_sweep.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <ostream>

#include "ciscal/core/error.h"
#include "ciscal/pa1/pa1_pipeline.h"
#include "ciscal/sim/synthetic.h"
#include "ciscal/solvers/methods/pivot_methods.h"

namespace ciscal {
namespace {

struct SweepMethod {
  const char* name;
  const char* pivot;  // id in ciscal/solvers/methods/pivot_methods.h
  bool corrected;
};

constexpr std::array<SweepMethod, 4> kMethods = {{
    {"algebraic_uncorrected", "algebraic", false},
    {"algebraic_corrected", "algebraic", true},
    {"joint_uncorrected", "markers", false},
    {"joint_corrected", "markers", true},
}};

// One trial of one cell; squared errors kept unrounded so that sums in
// trial order are exact whatever thread ran the trial.
struct TrialResult {
  std::array<double, kMethods.size()> post_error2{};  // NAN: failed
  // Squared bias summed over the pivot markers: [corrected][outside the
  // calibration volume], and the number of markers [outside].
  std::array<std::array<double, 2>, 2> bias2{};
  std::array<int, 2> bias_markers{};
  int num_markers = 0;
  int degree = 0;
  int num_outside = 0;
  double max_outside_mm = 0.0;
};

TrialResult RunTrial(const DistortionSweepConfig& config, double strength,
                     double sigma, int trial) {
  Rng rng = TrialRng(config.base_seed, trial);
  Pa1Scenario scenario = config.scenario;
  scenario.em_noise_mm = 0.0;  // DistortEmMeasurements adds it after
  Pa1Dataset data = GeneratePa1Dataset(scenario, &rng);
  const std::vector<PointCloud> true_markers = data.empivot.frames;
  const Box3 volume = BoundingBox(data.truth.c_expected);
  const PolynomialDistortion distortion =
      RandomPolynomialDistortion((volume.min + volume.max) / 2.0,
                                 (volume.max - volume.min).maxCoeff() / 2.0,
                                 config.distortion_degree, strength, &rng);
  DistortEmMeasurements(distortion, sigma, &rng, &data);

  const EmCorrection correction =
      CorrectEmPivot(data.calbody, data.calreadings, data.empivot.frames,
                     config.registration, config.fit);
  const DistortionFit& fit = correction.fit;
  const CorrectedFrames& corrected = correction.empivot;
  TrialResult result;
  result.degree = fit.degree;
  result.num_markers = corrected.num_points;
  result.num_outside = corrected.num_outside;
  result.max_outside_mm = corrected.max_outside_mm;
  for (const PointCloud& truth : true_markers) {
    const Eigen::Matrix3Xd distorted = distortion.Apply(truth).points();
    const Eigen::Matrix3Xd undone = fit.model.Correct(distorted);
    for (int i = 0; i < distorted.cols(); ++i) {
      const int outside = DistanceOutside(fit.model.box, distorted.col(i)) > 0;
      ++result.bias_markers[outside];
      result.bias2[0][outside] +=
          (distorted.col(i) - truth.point(i)).squaredNorm();
      result.bias2[1][outside] +=
          (undone.col(i) - truth.point(i)).squaredNorm();
    }
  }

  PivotCalibrationOptions options;
  options.registration = config.registration;
  options.refine.compute_covariance = false;  // only the post is compared
  for (size_t m = 0; m < kMethods.size(); ++m) {
    const std::vector<PointCloud>& frames =
        kMethods[m].corrected ? corrected.frames : data.empivot.frames;
    try {
      const PivotEstimate estimate =
          EstimatePivot(FindPivotMethod(kMethods[m].pivot), frames, options);
      result.post_error2[m] =
          (estimate.pivot.post - data.truth.em_post).squaredNorm();
    } catch (const InputError&) {
      result.post_error2[m] = NAN;
    }
  }
  return result;
}

double RootMean(double sum_squares, int count) {
  return count > 0 ? std::sqrt(sum_squares / count) : NAN;
}

}  // namespace

std::vector<DistortionSummary> RunDistortionSweep(
    const DistortionSweepConfig& config, const ProgressCallback& progress) {
  const size_t num_cells = config.strengths_mm.size() * config.sigmas_mm.size();
  const int64_t trials = config.trials;
  const std::vector<TrialResult> results =
      RunCellTrials<TrialResult>(config, RunTrial, progress);

  std::vector<DistortionSummary> rows;
  for (size_t cell = 0; cell < num_cells; ++cell) {
    double degree_sum = 0.0, max_outside = 0.0;
    int identity = 0, outside = 0, markers = 0;
    std::array<std::array<double, 2>, 2> bias2{};
    std::array<int, 2> bias_markers{};
    for (int64_t t = 0; t < trials; ++t) {
      const TrialResult& r = results[cell * trials + t];
      degree_sum += r.degree;
      if (r.degree == 0) ++identity;
      outside += r.num_outside;
      markers += r.num_markers;
      max_outside = std::max(max_outside, r.max_outside_mm);
      for (int c = 0; c < 2; ++c) {
        bias_markers[c] += r.bias_markers[c];
        for (int o = 0; o < 2; ++o) bias2[c][o] += r.bias2[c][o];
      }
    }
    for (size_t m = 0; m < kMethods.size(); ++m) {
      DistortionSummary row;
      row.method = kMethods[m].name;
      row.strength_mm = config.strengths_mm[cell / config.sigmas_mm.size()];
      row.sigma_mm = config.sigmas_mm[cell % config.sigmas_mm.size()];
      row.trials = config.trials;
      double sum = 0.0;
      for (int64_t t = 0; t < trials; ++t) {
        const double e2 = results[cell * trials + t].post_error2[m];
        if (std::isnan(e2)) {
          ++row.failures;
        } else {
          sum += e2;
        }
      }
      const int ok = row.trials - row.failures;
      row.post_rmse_mm = ok > 0 ? std::sqrt(sum / ok) : NAN;
      row.mean_degree = degree_sum / trials;
      row.identity_fraction = static_cast<double>(identity) / trials;
      row.outside_fraction =
          markers > 0 ? static_cast<double>(outside) / markers : 0.0;
      row.max_outside_mm = max_outside;
      const auto& bias = bias2[kMethods[m].corrected];
      row.marker_bias_rms_mm = RootMean(bias[0] + bias[1], markers);
      row.inside_bias_rms_mm = RootMean(bias[0], bias_markers[0]);
      row.outside_bias_rms_mm = RootMean(bias[1], bias_markers[1]);
      rows.push_back(row);
    }
  }
  return rows;
}

void WriteDistortionCsv(const std::vector<DistortionSummary>& rows,
                        std::ostream& out) {
  out << "method,strength_mm,sigma_mm,trials,failures,post_rmse_mm,"
         "marker_bias_rms_mm,inside_bias_rms_mm,outside_bias_rms_mm,"
         "mean_degree,identity_fraction,outside_fraction,max_outside_mm\n";
  char line[512];
  for (const DistortionSummary& r : rows) {
    std::snprintf(line, sizeof(line),
                  "%s,%g,%g,%d,%d,%.6g,%.6g,%.6g,%.6g,%.4g,%.4g,%.4g,%.4g\n",
                  r.method.c_str(), r.strength_mm, r.sigma_mm, r.trials,
                  r.failures, r.post_rmse_mm, r.marker_bias_rms_mm,
                  r.inside_bias_rms_mm, r.outside_bias_rms_mm, r.mean_degree,
                  r.identity_fraction, r.outside_fraction, r.max_outside_mm);
    out << line;
  }
}

void PrintDistortionTable(const std::vector<DistortionSummary>& rows,
                          std::ostream& out) {
  char line[512];
  std::snprintf(line, sizeof(line),
                "%-22s %8s %6s %6s %4s %9s %9s %9s %9s %6s %8s %8s %8s\n",
                "method", "strength", "sigma", "trials", "fail", "post RMSE",
                "bias all", "bias in", "bias out", "degree", "identity",
                "outside", "max out");
  out << line;
  for (const DistortionSummary& r : rows) {
    std::snprintf(line, sizeof(line),
                  "%-22s %8.2f %6.3f %6d %4d %9.4f %9.4f %9.4f %9.4f %6.2f "
                  "%8.2f %8.3f %8.1f\n",
                  r.method.c_str(), r.strength_mm, r.sigma_mm, r.trials,
                  r.failures, r.post_rmse_mm, r.marker_bias_rms_mm,
                  r.inside_bias_rms_mm, r.outside_bias_rms_mm, r.mean_degree,
                  r.identity_fraction, r.outside_fraction, r.max_outside_mm);
    out << line;
  }
  out << "(mm; bias: systematic error left at the true pivot markers, in and "
         "outside the calibration volume)\n";
}

}  // namespace ciscal
