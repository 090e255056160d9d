#include "ciscal/sim/random.h"

namespace ciscal {

Rng TrialRng(uint64_t base_seed, int trial) {
  std::seed_seq seq{static_cast<uint32_t>(base_seed),
                    static_cast<uint32_t>(base_seed >> 32),
                    static_cast<uint32_t>(trial)};
  return Rng(seq);
}

}  // namespace ciscal
