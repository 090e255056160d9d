// The distortion sweep's correctness: exact zero error without distortion
// and noise, thread-count independence, and the correction helping.

#include "bench/distortion_sweep.h"

#include <gtest/gtest.h>

#include <sstream>

namespace ciscal {
namespace {

const char* const kMethods[] = {"algebraic_uncorrected", "algebraic_corrected",
                                "joint_uncorrected", "joint_corrected"};

DistortionSweepConfig SmallSweep() {
  DistortionSweepConfig config;
  config.strengths_mm = {0.0, 2.0};
  config.sigmas_mm = {0.0, 0.2};
  config.trials = 6;
  config.base_seed = 41;
  return config;
}

TEST(DistortionSweep, RowsComeInCellThenMethodOrder) {
  const DistortionSweepConfig config = SmallSweep();
  const std::vector<DistortionSummary> rows = RunDistortionSweep(config);
  ASSERT_EQ(rows.size(), 2u * 2u * 4u);
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].method, kMethods[i % 4]);
    EXPECT_EQ(rows[i].strength_mm, config.strengths_mm[i / 8]);
    EXPECT_EQ(rows[i].sigma_mm, config.sigmas_mm[(i / 4) % 2]);
    EXPECT_EQ(rows[i].trials, 6);
  }
  std::ostringstream csv;
  WriteDistortionCsv(rows, csv);
  EXPECT_EQ(csv.str().substr(0, csv.str().find('\n')),
            "method,strength_mm,sigma_mm,trials,failures,post_rmse_mm,"
            "marker_bias_rms_mm,inside_bias_rms_mm,outside_bias_rms_mm,"
            "mean_degree,identity_fraction,outside_fraction,max_outside_mm");
}

TEST(DistortionSweep, NoDistortionAndNoNoiseHasZeroError) {
  DistortionSweepConfig config = SmallSweep();
  config.strengths_mm = {0.0};
  config.sigmas_mm = {0.0};
  for (const DistortionSummary& row : RunDistortionSweep(config)) {
    EXPECT_EQ(row.failures, 0) << row.method;
    EXPECT_LT(row.post_rmse_mm, 1e-8) << row.method;
    EXPECT_LT(row.marker_bias_rms_mm, 1e-9) << row.method;
    // C equals C_expected: nothing to correct.
    EXPECT_EQ(row.identity_fraction, 1.0);
    EXPECT_EQ(row.mean_degree, 0.0);
  }
}

TEST(DistortionSweep, ResultsDoNotDependOnTheThreadCount) {
  DistortionSweepConfig config = SmallSweep();
  config.threads = 1;
  const std::vector<DistortionSummary> one = RunDistortionSweep(config);
  config.threads = 3;
  const std::vector<DistortionSummary> three = RunDistortionSweep(config);
  ASSERT_EQ(one.size(), three.size());
  for (size_t i = 0; i < one.size(); ++i) {
    SCOPED_TRACE(one[i].method);
    // Bit for bit, not within a tolerance.
    EXPECT_EQ(one[i].post_rmse_mm, three[i].post_rmse_mm);
    EXPECT_EQ(one[i].marker_bias_rms_mm, three[i].marker_bias_rms_mm);
    EXPECT_EQ(one[i].outside_bias_rms_mm, three[i].outside_bias_rms_mm);
    EXPECT_EQ(one[i].mean_degree, three[i].mean_degree);
    EXPECT_EQ(one[i].identity_fraction, three[i].identity_fraction);
    EXPECT_EQ(one[i].outside_fraction, three[i].outside_fraction);
    EXPECT_EQ(one[i].max_outside_mm, three[i].max_outside_mm);
    EXPECT_EQ(one[i].failures, three[i].failures);
  }
}

TEST(DistortionSweep, CorrectionReducesTheErrorOfADistortedSet) {
  DistortionSweepConfig config = SmallSweep();
  config.strengths_mm = {2.0};
  config.sigmas_mm = {0.05};
  config.trials = 10;
  config.threads = 2;
  const std::vector<DistortionSummary> rows = RunDistortionSweep(config);
  ASSERT_EQ(rows.size(), 4u);
  for (const DistortionSummary& row : rows) EXPECT_EQ(row.failures, 0);
  // A 2 mm distortion is well above 0.05 mm noise: a correction is chosen.
  EXPECT_EQ(rows[0].identity_fraction, 0.0);
  EXPECT_GE(rows[0].mean_degree, 2.0);
  // Corrected below uncorrected, for the pivot markers and for both methods.
  EXPECT_LT(rows[1].marker_bias_rms_mm, 0.5 * rows[0].marker_bias_rms_mm);
  EXPECT_LT(rows[1].inside_bias_rms_mm, 0.25 * rows[0].inside_bias_rms_mm);
  EXPECT_LT(rows[1].post_rmse_mm, 0.5 * rows[0].post_rmse_mm);
  EXPECT_LT(rows[3].post_rmse_mm, 0.5 * rows[2].post_rmse_mm);
  // The uncorrected error is the distortion's, far above the noise's.
  EXPECT_GT(rows[0].post_rmse_mm, 0.5);
}

}  // namespace
}  // namespace ciscal
