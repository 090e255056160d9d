// The PA2 sweep's correctness: exact navigation without distortion and
// noise, thread-count independence, the correction's effect against the
// distortion, and the course sets' rows against compare_app's figures.

#include "bench/pa2_sweep.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "tests/test_support.h"

namespace ciscal {
namespace {

Pa2SweepConfig SmallSweep() {
  Pa2SweepConfig config;
  config.strengths_mm = {0.0, 2.0};
  config.sigmas_mm = {0.1};
  config.trials = 1;
  config.budget_trials = 20;
  config.base_seed = 43;
  return config;
}

TEST(Pa2Sweep, RowsComeInCellThenMethodOrder) {
  const Pa2SweepConfig config = SmallSweep();
  const std::vector<Pa2Summary> rows = RunPa2Sweep(config);
  const std::vector<std::string> methods = Pa2SweepMethods();
  ASSERT_EQ(methods.size(), 4u);
  ASSERT_EQ(rows.size(), 2u * methods.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].method, methods[i % methods.size()]);
    EXPECT_EQ(rows[i].strength_mm, config.strengths_mm[i / methods.size()]);
    EXPECT_EQ(rows[i].failures, 0) << rows[i].method;
    // Only the default method (last) has a budget.
    EXPECT_EQ(std::isnan(rows[i].coverage),
              i % methods.size() != methods.size() - 1);
  }
  // The course's recipe is its own baseline.
  EXPECT_DOUBLE_EQ(rows[0].worst_ratio_mean, 1.0);
  // A header line and one line per row.
  std::ostringstream csv;
  WritePa2Csv(rows, csv);
  const std::string text = csv.str();
  EXPECT_THAT(text, testing::StartsWith(
                        "source,method,strength_mm,sigma_mm,trials,failures,"
                        "worst_mean_mm,rms_mm,worst_ratio_mean,worst_ratio_max,"
                        "coverage,median_radius_mm,median_error_mm\nsynthetic,"
                        "course_recipe,0,0.1,1,0,"));
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'),
            static_cast<std::ptrdiff_t>(rows.size() + 1));
}

TEST(Pa2Sweep, NoDistortionAndNoNoiseNavigatesExactly) {
  Pa2SweepConfig config = SmallSweep();
  config.strengths_mm = {0.0};
  config.sigmas_mm = {0.0};
  for (const Pa2Summary& row : RunPa2Sweep(config)) {
    EXPECT_EQ(row.failures, 0) << row.method;
    EXPECT_LT(row.worst_mean_mm, 1e-6) << row.method;
  }
}

// Without noise a 2 mm RMS cubic distortion is undone: exactly by the field
// model (measured = true + d(true), which holds the cubic), which ciscal's
// default chooses, to a fraction of a micrometre by the course's correction
// model, which cannot hold its inverse.
TEST(Pa2Sweep, TheCorrectionUndoesANoiseFreeDistortion) {
  Pa2SweepConfig config = SmallSweep();
  config.strengths_mm = {2.0};
  config.sigmas_mm = {0.0};
  const std::vector<Pa2Summary> rows = RunPa2Sweep(config);
  ASSERT_EQ(rows[0].method, "course_recipe");
  EXPECT_GT(rows[0].worst_mean_mm, 1e-5);
  EXPECT_LT(rows[0].worst_mean_mm, 1e-3);
  for (size_t i = 1; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].failures, 0) << rows[i].method;
    EXPECT_LT(rows[i].worst_mean_mm, 1e-5) << rows[i].method;
  }
}

TEST(Pa2Sweep, ResultsDoNotDependOnTheThreadCount) {
  Pa2SweepConfig config = SmallSweep();
  config.threads = 1;
  std::ostringstream one, two;
  WritePa2Csv(RunPa2Sweep(config), one);
  config.threads = 2;
  WritePa2Csv(RunPa2Sweep(config), two);
  EXPECT_EQ(one.str(), two.str());
}

// On the course's set c the rows hold what compare_app and pa2_app print:
// the course's output2 0.0424 mm from the truth at its worst point, ciscal's
// default 0.0082 mm.
TEST(Pa2Sweep, CourseSetRowsMatchTheApps) {
  const std::string dir = Pa2DataDir();
  const std::string root = dir + "/pa2-debug-c";
  if (dir.empty() || !PathExists(root + "-auxilliary2.txt")) {
    GTEST_SKIP() << "no " << root;
  }
  const std::vector<Pa2Summary> rows = RunPa2CourseSets({root}, 20, 1, 1);
  ASSERT_EQ(rows.size(), 1u + Pa2SweepMethods().size());
  EXPECT_EQ(rows[0].source, "pa2-debug-c");
  EXPECT_EQ(rows[0].method, "course_output2");
  EXPECT_NEAR(rows[0].worst_mean_mm, 0.0424, 5e-4);
  const Pa2Summary& markers = rows.back();
  EXPECT_EQ(markers.method, "markers");
  EXPECT_NEAR(markers.worst_mean_mm, 0.0082, 5e-4);
  EXPECT_NEAR(markers.worst_ratio_mean,
              markers.worst_mean_mm / rows[0].worst_mean_mm, 1e-12);
  EXPECT_GE(markers.coverage, 0.0);
  EXPECT_LE(markers.coverage, 1.0);
}

}  // namespace
}  // namespace ciscal
