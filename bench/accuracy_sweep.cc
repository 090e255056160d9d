#include "bench/accuracy_sweep.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <ostream>
#include <tuple>

#include "ciscal/core/error.h"
#include "ciscal/core/text_reader.h"
#include "ciscal/solvers/uncertainty/pivot_crlb.h"

namespace ciscal {
namespace {

constexpr char kTrialsHeader[] =
    "method,sigma_mm,outlier_fraction,base_seed,trial,failed,post_error2_mm2,"
    "tip_error2_mm2,post_crlb_trace_mm2";

// The trace of the post's bound for one recording, from its inlier frames.
double CrlbTrace(const SyntheticPivot& recording, const Vec3& sigma) {
  if (sigma.minCoeff() <= 0.0) return 0.0;
  std::vector<Rigid3> inliers;
  for (size_t k = 0; k < recording.poses.size(); ++k) {
    if (!std::binary_search(recording.outlier_frames.begin(),
                            recording.outlier_frames.end(),
                            static_cast<int>(k))) {
      inliers.push_back(recording.poses[k]);
    }
  }
  return PivotPostCrlb(inliers, recording.geometry, recording.tip, sigma)
      .trace();
}

std::vector<TrialRecord> RunTrial(const SweepConfig& config, double sigma,
                                  double fraction, int trial) {
  PivotScenario scenario = config.scenario;
  scenario.noise_sigma_mm = sigma;
  scenario.outlier_fraction = fraction;
  Rng rng = TrialRng(config.base_seed, trial);
  const SyntheticPivot recording = GeneratePivotRecording(scenario, &rng);
  const double crlb_trace =
      CrlbTrace(recording, CombinedSigma(sigma, scenario.noise));
  std::vector<TrialRecord> records;
  for (const BenchMethod& method : config.methods) {
    TrialRecord record;
    record.method = method.name;
    record.sigma_mm = sigma;
    record.outlier_fraction = fraction;
    record.base_seed = config.base_seed;
    record.trial = trial;
    record.post_crlb_trace = crlb_trace;
    try {
      const MethodEstimate estimate = method.solve(recording.frames);
      record.post_error2 = (estimate.post - recording.post).squaredNorm();
      record.tip_error2 =
          std::pow(TipError(estimate, recording.geometry, recording.tip), 2);
    } catch (const InputError&) {
      record.failed = true;
    }
    records.push_back(record);
  }
  return records;
}

}  // namespace

std::vector<TrialRecord> RunSweep(const SweepConfig& config,
                                  const ProgressCallback& progress) {
  CHECK_GE(config.num_shards, 1);
  CHECK(config.shard >= 0 && config.shard < config.num_shards);
  const int64_t first =
      int64_t{config.shard} * config.trials / config.num_shards;
  const int64_t last =
      int64_t{config.shard + 1} * config.trials / config.num_shards;
  struct Unit {
    double sigma;
    double fraction;
    int trial;
  };
  std::vector<Unit> units;
  for (double sigma : config.sigmas_mm) {
    for (double fraction : config.outlier_fractions) {
      for (int64_t t = first; t < last; ++t) {
        units.push_back({sigma, fraction, static_cast<int>(t)});
      }
    }
  }
  std::vector<std::vector<TrialRecord>> results(units.size());
  ParallelFor(
      units.size(), config.threads,
      [&](int64_t i) {
        results[i] =
            RunTrial(config, units[i].sigma, units[i].fraction, units[i].trial);
      },
      progress);

  std::vector<TrialRecord> records;
  for (const auto& unit_records : results) {
    records.insert(records.end(), unit_records.begin(), unit_records.end());
  }
  return records;
}

std::vector<CellSummary> Aggregate(std::vector<TrialRecord> records) {
  std::map<std::string, int> method_order;
  for (const TrialRecord& r : records) {
    method_order.emplace(r.method, method_order.size());
  }
  const auto key = [&](const TrialRecord& r) {
    return std::make_tuple(r.sigma_mm, r.outlier_fraction,
                           method_order.at(r.method), r.trial);
  };
  std::stable_sort(records.begin(), records.end(),
                   [&](const TrialRecord& a, const TrialRecord& b) {
                     return key(a) < key(b);
                   });
  std::vector<CellSummary> rows;
  double post_sum = 0.0, tip_sum = 0.0, crlb_sum = 0.0;
  const auto finish = [&] {
    if (rows.empty()) return;
    CellSummary& row = rows.back();
    const int ok = row.trials - row.failures;
    row.post_rmse_mm = ok > 0 ? std::sqrt(post_sum / ok) : NAN;
    row.tip_rmse_mm = ok > 0 ? std::sqrt(tip_sum / ok) : NAN;
    row.post_crlb_mm = std::sqrt(crlb_sum / row.trials);
  };
  for (size_t i = 0; i < records.size(); ++i) {
    const TrialRecord& r = records[i];
    if (i > 0 && key(records[i - 1]) == key(r)) {
      throw InputError("trial " + std::to_string(r.trial) + " of " + r.method +
                       " appears twice (overlapping shards?)");
    }
    if (r.base_seed != records[0].base_seed) {
      throw InputError("records of different base seeds cannot be merged");
    }
    if (rows.empty() || rows.back().method != r.method ||
        rows.back().sigma_mm != r.sigma_mm ||
        rows.back().outlier_fraction != r.outlier_fraction) {
      finish();
      rows.push_back({r.method, r.sigma_mm, r.outlier_fraction});
      post_sum = tip_sum = crlb_sum = 0.0;
    }
    CellSummary& row = rows.back();
    ++row.trials;
    crlb_sum += r.post_crlb_trace;
    if (r.failed) {
      ++row.failures;
    } else {
      post_sum += r.post_error2;
      tip_sum += r.tip_error2;
    }
  }
  finish();
  return rows;
}

void WriteTrialsCsv(const std::vector<TrialRecord>& records,
                    std::ostream& out) {
  out << kTrialsHeader << "\n";
  char line[512];
  for (const TrialRecord& r : records) {
    std::snprintf(
        line, sizeof(line), "%s,%.17g,%.17g,%llu,%d,%d,%.17g,%.17g,%.17g\n",
        r.method.c_str(), r.sigma_mm, r.outlier_fraction,
        static_cast<unsigned long long>(r.base_seed), r.trial, r.failed ? 1 : 0,
        r.post_error2, r.tip_error2, r.post_crlb_trace);
    out << line;
  }
}

std::vector<TrialRecord> ReadTrialsCsv(const std::string& path) {
  TextReader reader(path);
  std::string line;
  if (!reader.NextLine(&line) || line != kTrialsHeader) {
    reader.Fail("expected the header '" + std::string(kTrialsHeader) + "'");
  }
  const auto number = [&](const std::string& field) {
    double value = 0.0;
    if (!ParseFiniteDouble(field, &value)) {
      reader.Fail("not a number: " + QuoteForMessage(field));
    }
    return value;
  };
  const auto whole = [&](const std::string& field) {
    uint64_t value = 0;
    if (!ParseUnsignedInteger(field, &value)) {
      reader.Fail("not a whole number: " + QuoteForMessage(field));
    }
    return value;
  };
  std::vector<TrialRecord> records;
  while (reader.NextLine(&line)) {
    const std::vector<std::string> fields = SplitAndTrim(line, ',');
    if (fields.size() != 9) {
      reader.Fail("expected 9 fields, found " + std::to_string(fields.size()));
    }
    TrialRecord r;
    r.method = fields[0];
    r.sigma_mm = number(fields[1]);
    r.outlier_fraction = number(fields[2]);
    r.base_seed = whole(fields[3]);
    const uint64_t trial = whole(fields[4]);
    if (trial > static_cast<uint64_t>(std::numeric_limits<int>::max())) {
      reader.Fail("trial index too large: " + QuoteForMessage(fields[4]));
    }
    r.trial = static_cast<int>(trial);
    if (fields[5] != "0" && fields[5] != "1") {
      reader.Fail("failed must be 0 or 1, got " + QuoteForMessage(fields[5]));
    }
    r.failed = fields[5] == "1";
    r.post_error2 = number(fields[6]);
    r.tip_error2 = number(fields[7]);
    r.post_crlb_trace = number(fields[8]);
    records.push_back(r);
  }
  return records;
}

void WriteSummaryCsv(const std::vector<CellSummary>& rows, std::ostream& out) {
  out << "method,sigma_mm,outlier_fraction,trials,failures,post_rmse_mm,"
         "tip_rmse_mm,post_crlb_mm,post_ratio_to_crlb\n";
  char line[512];
  for (const CellSummary& r : rows) {
    const double ratio =
        r.post_crlb_mm > 0.0 ? r.post_rmse_mm / r.post_crlb_mm : NAN;
    std::snprintf(line, sizeof(line), "%s,%g,%g,%d,%d,%.6g,%.6g,%.6g,%.4f\n",
                  r.method.c_str(), r.sigma_mm, r.outlier_fraction, r.trials,
                  r.failures, r.post_rmse_mm, r.tip_rmse_mm, r.post_crlb_mm,
                  ratio);
    out << line;
  }
}

void PrintSummaryTable(const std::vector<CellSummary>& rows,
                       std::ostream& out) {
  char line[512];
  std::snprintf(line, sizeof(line),
                "%-26s %7s %8s %7s %5s %12s %11s %12s %7s\n", "method", "sigma",
                "outliers", "trials", "fail", "post RMSE mm", "tip RMSE mm",
                "post CRLB mm", "ratio");
  out << line;
  for (const CellSummary& r : rows) {
    const double ratio =
        r.post_crlb_mm > 0.0 ? r.post_rmse_mm / r.post_crlb_mm : NAN;
    std::snprintf(line, sizeof(line),
                  "%-26s %7.3f %8.2f %7d %5d %12.4f %11.4f %12.4f %7.3f\n",
                  r.method.c_str(), r.sigma_mm, r.outlier_fraction, r.trials,
                  r.failures, r.post_rmse_mm, r.tip_rmse_mm, r.post_crlb_mm,
                  ratio);
    out << line;
  }
}

}  // namespace ciscal
