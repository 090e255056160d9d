#include "bench/parallel_for.h"

#include <glog/logging.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace ciscal {
namespace {

constexpr auto kProgressInterval = std::chrono::seconds(2);

}  // namespace

void ParallelFor(int64_t count, int threads,
                 const std::function<void(int64_t)>& work,
                 const ProgressCallback& progress) {
  CHECK_GE(threads, 1);
  std::atomic<int64_t> next{0};
  std::atomic<int64_t> done{0};
  std::mutex mutex;
  std::condition_variable finished;
  int running = threads;
  const auto worker = [&] {
    for (int64_t i; (i = next.fetch_add(1)) < count;) {
      work(i);
      ++done;
    }
    std::lock_guard<std::mutex> lock(mutex);
    if (--running == 0) finished.notify_all();
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  {
    std::unique_lock<std::mutex> lock(mutex);
    while (!finished.wait_for(lock, kProgressInterval,
                              [&] { return running == 0; })) {
      if (progress) progress(done.load(), count);
    }
  }
  for (std::thread& thread : pool) thread.join();
}

}  // namespace ciscal
