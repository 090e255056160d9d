#ifndef CISCAL_BENCH_PARALLEL_FOR_H_
#define CISCAL_BENCH_PARALLEL_FOR_H_

#include <cstdint>
#include <functional>
#include <vector>

namespace ciscal {

// Called now and then from the calling thread with trials done and total.
using ProgressCallback = std::function<void(int64_t done, int64_t total)>;

// Calls work(i) for every i in [0, count) on `threads` threads, each index
// once, and `progress` now and then from the calling thread. Callers write
// results into slot i, so the outcome does not depend on the thread count.
void ParallelFor(int64_t count, int threads,
                 const std::function<void(int64_t)>& work,
                 const ProgressCallback& progress = {});

// The trials of a sweep over config.strengths_mm x config.sigmas_mm (sigma
// varying fastest): trial(config, strength, sigma, t) for every cell and t in
// [0, config.trials) on config.threads threads, results in cell-major, then
// trial order, whatever the thread count.
template <typename Result, typename Config, typename Trial>
std::vector<Result> RunCellTrials(const Config& config, const Trial& trial,
                                  const ProgressCallback& progress = {}) {
  const std::vector<double>& sigmas = config.sigmas_mm;
  const int64_t n = config.trials;
  std::vector<Result> results(config.strengths_mm.size() * sigmas.size() * n);
  ParallelFor(
      static_cast<int64_t>(results.size()), config.threads,
      [&](int64_t i) {
        const size_t cell = i / n;
        results[i] =
            trial(config, config.strengths_mm[cell / sigmas.size()],
                  sigmas[cell % sigmas.size()], static_cast<int>(i % n));
      },
      progress);
  return results;
}

}  // namespace ciscal

#endif  // CISCAL_BENCH_PARALLEL_FOR_H_
