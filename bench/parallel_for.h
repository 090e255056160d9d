#ifndef CISCAL_BENCH_PARALLEL_FOR_H_
#define CISCAL_BENCH_PARALLEL_FOR_H_

#include <cstdint>
#include <functional>

namespace ciscal {

// Called now and then from the calling thread with trials done and total.
using ProgressCallback = std::function<void(int64_t done, int64_t total)>;

// Calls work(i) for every i in [0, count) on `threads` threads, each index
// once, and `progress` now and then from the calling thread. Callers write
// results into slot i, so the outcome does not depend on the thread count.
void ParallelFor(int64_t count, int threads,
                 const std::function<void(int64_t)>& work,
                 const ProgressCallback& progress = {});

}  // namespace ciscal

#endif  // CISCAL_BENCH_PARALLEL_FOR_H_
