#ifndef CISCAL_SIM_RANDOM_H_
#define CISCAL_SIM_RANDOM_H_

#include <cstdint>
#include <random>

namespace ciscal {

// The random engine of every generator. Generators take it explicitly, so
// callers fix and print the seed.
using Rng = std::mt19937_64;

// The one seeding scheme of every harness that runs many trials: trial
// `trial` draws from an engine seeded with seed_seq(base seed, trial) alone,
// so a trial is the same whatever the thread, shard or trial count that
// runs it.
Rng TrialRng(uint64_t base_seed, int trial);

}  // namespace ciscal

#endif  // CISCAL_SIM_RANDOM_H_
