// The accuracy harness's correctness: exact zero-noise results, exact
// shard merges, thread-count independence.

#include "bench/accuracy_sweep.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "bench/registration_sweep.h"
#include "ciscal/core/error.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

SweepConfig SmallSweep() {
  SweepConfig config;
  config.sigmas_mm = {0.0, 0.3};
  config.outlier_fractions = {0.0, 0.25};
  // The closed forms and one method of each Ceres model keep the test quick.
  config.methods = SelectBenchMethods(
      "algebraic_first_frame,algebraic_averaged,sphere,ceres_pose_cauchy,"
      "ceres_joint_huber");
  config.trials = 13;
  config.base_seed = 77;
  return config;
}

void ExpectSameRows(const std::vector<CellSummary>& a,
                    const std::vector<CellSummary>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].method, b[i].method);
    EXPECT_EQ(a[i].sigma_mm, b[i].sigma_mm);
    EXPECT_EQ(a[i].outlier_fraction, b[i].outlier_fraction);
    EXPECT_EQ(a[i].trials, b[i].trials);
    EXPECT_EQ(a[i].failures, b[i].failures);
    // Bit for bit, not within a tolerance.
    EXPECT_EQ(a[i].post_rmse_mm, b[i].post_rmse_mm) << a[i].method;
    EXPECT_EQ(a[i].tip_rmse_mm, b[i].tip_rmse_mm) << a[i].method;
    EXPECT_EQ(a[i].post_crlb_mm, b[i].post_crlb_mm) << a[i].method;
  }
}

TEST(AccuracySweep, ZeroNoiseHasZeroError) {
  SweepConfig config = SmallSweep();
  config.sigmas_mm = {0.0};
  config.outlier_fractions = {0.0};
  const std::vector<CellSummary> rows = Aggregate(RunSweep(config));
  ASSERT_EQ(rows.size(), config.methods.size());
  for (const CellSummary& row : rows) {
    EXPECT_EQ(row.trials, 13);
    EXPECT_EQ(row.failures, 0);
    EXPECT_LT(row.post_rmse_mm, 1e-8) << row.method;
    EXPECT_LT(row.tip_rmse_mm, 1e-8) << row.method;
    EXPECT_EQ(row.post_crlb_mm, 0.0);
  }
}

TEST(AccuracySweep, NoiseGivesErrorAboveTheBound) {
  SweepConfig config = SmallSweep();
  config.sigmas_mm = {0.5};
  config.outlier_fractions = {0.0};
  config.trials = 100;
  for (const CellSummary& row : Aggregate(RunSweep(config))) {
    EXPECT_GT(row.post_crlb_mm, 0.0);
    // Over 100 trials an unbiased estimator's RMSE estimate falls below
    // 0.85 of its true value with negligible probability.
    EXPECT_GT(row.post_rmse_mm, 0.85 * row.post_crlb_mm) << row.method;
    EXPECT_GT(row.tip_rmse_mm, 0.0);
  }
}

// The bound against a Monte Carlo of the maximum-likelihood estimator (the
// joint marker model): first-order theory, so close but not exact. Over 200
// trials the RMSE estimate's relative spread is about 3%.
TEST(AccuracySweep, JointModelAttainsTheBound) {
  SweepConfig config = SmallSweep();
  config.sigmas_mm = {0.5};
  config.outlier_fractions = {0.0};
  config.trials = 200;
  config.threads = 2;
  config.methods = SelectBenchMethods("ceres_joint_trivial");
  const std::vector<CellSummary> rows = Aggregate(RunSweep(config));
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_NEAR(rows[0].post_rmse_mm / rows[0].post_crlb_mm, 1.0, 0.1);
}

TEST(AccuracySweep, ThreadCountDoesNotChangeResults) {
  SweepConfig one = SmallSweep();
  SweepConfig two = one;
  two.threads = 2;
  SweepConfig five = one;
  five.threads = 5;
  const auto rows = Aggregate(RunSweep(one));
  ExpectSameRows(rows, Aggregate(RunSweep(two)));
  ExpectSameRows(rows, Aggregate(RunSweep(five)));
}

TEST(AccuracySweep, MergedShardsEqualASingleRun) {
  const SweepConfig config = SmallSweep();
  const std::vector<CellSummary> single = Aggregate(RunSweep(config));
  TempDir dir;
  std::vector<TrialRecord> merged;
  // Shards read back in reverse order, through the CSV files.
  for (int shard = 2; shard >= 0; --shard) {
    SweepConfig part = config;
    part.shard = shard;
    part.num_shards = 3;
    std::ostringstream csv;
    WriteTrialsCsv(RunSweep(part), csv);
    const std::string path =
        dir.Write("shard" + std::to_string(shard) + ".csv", csv.str());
    const std::vector<TrialRecord> records = ReadTrialsCsv(path);
    merged.insert(merged.end(), records.begin(), records.end());
  }
  ExpectSameRows(single, Aggregate(merged));
  std::ostringstream a, b;
  WriteSummaryCsv(single, a);
  WriteSummaryCsv(Aggregate(merged), b);
  EXPECT_EQ(a.str(), b.str());
}

TEST(AccuracySweep, ShardsPartitionTheTrials) {
  SweepConfig config = SmallSweep();
  config.num_shards = 4;
  int total = 0;
  for (config.shard = 0; config.shard < 4; ++config.shard) {
    total += static_cast<int>(RunSweep(config).size());
  }
  EXPECT_EQ(total, 2 * 2 * 13 * static_cast<int>(config.methods.size()));
}

TEST(AccuracySweep, MergeRefusesOverlapsAndMixedSeeds) {
  SweepConfig config = SmallSweep();
  config.trials = 2;
  std::vector<TrialRecord> records = RunSweep(config);
  std::vector<TrialRecord> twice = records;
  twice.insert(twice.end(), records.begin(), records.end());
  EXPECT_THROW(Aggregate(twice), InputError);
  std::vector<TrialRecord> mixed = records;
  mixed.back().base_seed += 1;
  EXPECT_THROW(Aggregate(mixed), InputError);
}

TEST(AccuracySweep, TrialsCsvReaderRefusesBadFiles) {
  TempDir dir;
  EXPECT_THROW(ReadTrialsCsv(dir.path() + "/missing.csv"), InputError);
  EXPECT_THROW(ReadTrialsCsv(dir.Write("a.csv", "method,x\n")), InputError);
  std::ostringstream csv;
  WriteTrialsCsv({}, csv);
  EXPECT_THROW(ReadTrialsCsv(dir.Write("b.csv", csv.str() + "m,1,2\n")),
               InputError);
  EXPECT_THROW(
      ReadTrialsCsv(dir.Write("c.csv", csv.str() + "m,x,0,1,0,0,1,1,1\n")),
      InputError);
  // The message names the file and line, like every reader's.
  EXPECT_THAT(
      [&] {
        ReadTrialsCsv(dir.Write("d.csv", csv.str() + "m,0,0,x,0,0,1,1,1\n"));
      },
      testing::ThrowsMessage<InputError>(
          testing::HasSubstr("d.csv:2: not a whole number: \"x\"")));
  EXPECT_THROW(
      ReadTrialsCsv(dir.Write("n.csv", csv.str() + "m,0,0,1,0,0,nan,1,1\n")),
      InputError);
  EXPECT_THROW(
      ReadTrialsCsv(dir.Write("e.csv", csv.str() + "m,0,0,1,0,2,1,1,1\n")),
      InputError);
}

TEST(AccuracySweep, TrialSeedsDependOnBaseAndIndexOnly) {
  EXPECT_EQ(TrialRng(5, 3)(), TrialRng(5, 3)());
  EXPECT_NE(TrialRng(5, 3)(), TrialRng(5, 4)());
  EXPECT_NE(TrialRng(5, 3)(), TrialRng(6, 3)());
}

TEST(BenchMethods, SelectsByNameAndRefusesUnknownNames) {
  EXPECT_EQ(SelectBenchMethods("all").size(), AllBenchMethods().size());
  const auto two = SelectBenchMethods("sphere,algebraic_first_frame");
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0].name, "sphere");
  EXPECT_THROW(SelectBenchMethods("sphere,nope"), InputError);
}

TEST(BenchMethods, TipErrorIsFrameIndependent) {
  Rng rng(4);
  const PointCloud geometry = RandomPoints(6, 40.0, &rng);
  const Vec3 tip(1.0, 2.0, -150.0);
  // The same calibration expressed in another probe frame has no error...
  const Rigid3 other = RandomRigid(50.0, &rng);
  MethodEstimate estimate{geometry.Transformed(other), other * tip,
                          Vec3::Zero()};
  EXPECT_LT(TipError(estimate, geometry, tip), 1e-9);
  // ...and a tip moved by 1 mm in that frame is 1 mm off.
  estimate.tip += other.linear() * Vec3(0.0, 1.0, 0.0);
  EXPECT_NEAR(TipError(estimate, geometry, tip), 1.0, 1e-9);
}

}  // namespace
}  // namespace ciscal

namespace ciscal {
namespace {

TEST(RegistrationSweep, ZeroNoiseHasZeroError) {
  RegistrationSweepConfig config;
  config.num_points = {4, 9};
  config.sigmas_mm = {0.0};
  config.trials = 20;
  for (const RegistrationSummary& row : RunRegistrationSweep(config)) {
    EXPECT_LT(row.fre_rms_mm, 1e-9);
    EXPECT_LT(row.tre_rms_mm, 1e-9);
    EXPECT_EQ(row.tre_predicted_mm, 0.0);
  }
}

TEST(RegistrationSweep, MeasuredErrorsMatchFitzpatrick) {
  RegistrationSweepConfig config;
  config.num_points = {6, 16};
  config.sigmas_mm = {0.5};
  config.trials = 2000;
  const auto rows = RunRegistrationSweep(config);
  ASSERT_EQ(rows.size(), 4u);
  for (const RegistrationSummary& row : rows) {
    EXPECT_NEAR(row.fre_rms_mm / row.fre_predicted_mm, 1.0, 0.05);
    EXPECT_NEAR(row.tre_rms_mm / row.tre_predicted_mm, 1.0, 0.1);
  }
  // Horn and SVD find the same optimum.
  EXPECT_NEAR(rows[0].tre_rms_mm, rows[1].tre_rms_mm, 1e-9);
}

}  // namespace
}  // namespace ciscal
