#ifndef CISCAL_BENCH_ACCURACY_SWEEP_H_
#define CISCAL_BENCH_ACCURACY_SWEEP_H_

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "bench/bench_methods.h"
#include "bench/parallel_for.h"
#include "ciscal/sim/synthetic.h"

namespace ciscal {

// A sweep of noise sigma x outlier fraction x method over seeded trials.
struct SweepConfig {
  std::vector<double> sigmas_mm = {0.0, 0.1, 0.25, 0.5, 1.0};
  std::vector<double> outlier_fractions = {0.0};
  std::vector<BenchMethod> methods;
  // Everything else about the recordings (markers, frames, angle range,
  // anisotropic noise, glitches, distortion); its sigma and outlier
  // fraction are set per cell.
  PivotScenario scenario;
  int trials = 100;
  uint64_t base_seed = 1;
  // This run does trials [shard * trials / num_shards,
  // (shard + 1) * trials / num_shards) of every cell.
  int shard = 0;
  int num_shards = 1;
  int threads = 1;
};

// One method on one trial of one cell. Errors are kept squared and unrounded
// so that aggregates are exact sums.
struct TrialRecord {
  std::string method;
  double sigma_mm = 0.0;
  double outlier_fraction = 0.0;
  uint64_t base_seed = 0;
  int trial = 0;
  bool failed = false;           // the method threw InputError
  double post_error2 = 0.0;      // mm^2
  double tip_error2 = 0.0;       // mm^2, see TipError
  double post_crlb_trace = 0.0;  // mm^2, trace of the post's bound
};

// Runs this shard's trials on `threads` threads. Records come back ordered
// by cell (sigma, fraction), trial and method, whatever the thread count.
// The bound is computed from the inlier frames (what an estimator told the
// outliers would attain) under the Gaussian part of the noise; it is 0 when
// that noise is 0.
std::vector<TrialRecord> RunSweep(const SweepConfig& config,
                                  const ProgressCallback& progress = {});

// One aggregated row: RMSEs over the trials that did not fail.
struct CellSummary {
  std::string method;
  double sigma_mm = 0.0;
  double outlier_fraction = 0.0;
  int trials = 0;
  int failures = 0;
  double post_rmse_mm = 0.0;
  double tip_rmse_mm = 0.0;
  double post_crlb_mm = 0.0;  // sqrt(mean trace of the bound)
};

// Aggregates records from one run or several shards: cells in the order
// (sigma, fraction, method as first seen), sums taken in trial order, so
// merged shards give bit-identical figures to a single run. Throws
// InputError on a trial that appears twice or mixed base seeds.
std::vector<CellSummary> Aggregate(std::vector<TrialRecord> records);

// Per-trial CSV with every number printed exactly (%.17g), the input of a
// merge; and its reader (InputError on a malformed file).
void WriteTrialsCsv(const std::vector<TrialRecord>& records, std::ostream& out);
std::vector<TrialRecord> ReadTrialsCsv(const std::string& path);

// The aggregated CSV, columns method,sigma_mm,outlier_fraction,trials,
// failures,post_rmse_mm,tip_rmse_mm,post_crlb_mm,post_ratio_to_crlb.
void WriteSummaryCsv(const std::vector<CellSummary>& rows, std::ostream& out);
// A table for people.
void PrintSummaryTable(const std::vector<CellSummary>& rows, std::ostream& out);

}  // namespace ciscal

#endif  // CISCAL_BENCH_ACCURACY_SWEEP_H_
