// scenarios: the pivot methods on recordings that look like real ones
// (bench/scenario_sweep.h), peers beside ciscal's methods in one seeded run.
//
//   scenarios [--scenarios=all|NAME,...] [--trials=300] [--seed=2026]
//             [--threads=2] [--out=scenarios.csv]

#include <gflags/gflags.h>

#include <cstdio>
#include <fstream>
#include <iostream>

#include "apps/app_main.h"
#include "bench/scenario_sweep.h"
#include "ciscal/core/error.h"

DEFINE_string(scenarios, "all",
              "all, or comma-separated: clean, segments, transit_tail, "
              "correlated, real_like, sessions");
DEFINE_int32(trials, 300, "trials per scenario");
DEFINE_uint64(seed, 2026, "base seed; trial i uses TrialRng(seed, i)");
DEFINE_int32(threads, 2, "worker threads (results do not depend on it)");
DEFINE_string(out, "", "CSV file to write (none when empty)");

int main(int argc, char** argv) {
  return ciscal::AppMain(
      argc, argv,
      "scenarios [--scenarios=all] [--trials=300] [--seed=2026] "
      "[--threads=2] [--out=FILE]",
      [](const std::vector<std::string>&) {
        using namespace ciscal;
        if (FLAGS_trials < 1) throw InputError("--trials must be >= 1");
        if (FLAGS_threads < 1) throw InputError("--threads must be >= 1");
        ScenarioSweepConfig config;
        config.scenarios = SelectScenarios(FLAGS_scenarios);
        config.trials = FLAGS_trials;
        config.base_seed = FLAGS_seed;
        config.threads = FLAGS_threads;
        std::printf("scenarios: base seed %llu, %d trials per scenario\n",
                    static_cast<unsigned long long>(FLAGS_seed), FLAGS_trials);
        const std::vector<ScenarioSummary> rows = RunScenarioSweep(config);
        PrintScenarioTable(rows, std::cout);
        if (!FLAGS_out.empty()) {
          std::ofstream out(FLAGS_out);
          if (!out) throw InputError("cannot write " + FLAGS_out);
          WriteScenarioCsv(rows, out);
        }
        return 0;
      });
}
