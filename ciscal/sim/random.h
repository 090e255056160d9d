#ifndef CISCAL_SIM_RANDOM_H_
#define CISCAL_SIM_RANDOM_H_

#include <Eigen/Core>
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

// Three draws into a vector, z first, then y, then x: the order gcc gives
// Vec3(draw(), draw(), draw()) its arguments, in which the committed data
// and bench results were drawn. C++ leaves that order to the compiler
// (clang goes x first), so no generator draws twice in one expression.
template <typename Draw>
Eigen::Vector3d DrawZyx(Draw&& draw) {
  const double z = draw();
  const double y = draw();
  const double x = draw();
  return Eigen::Vector3d(x, y, z);
}

}  // namespace ciscal

#endif  // CISCAL_SIM_RANDOM_H_
