// The accuracy app as a user runs it: the documented shard-and-merge
// commands give the single run's CSV byte for byte; bad flags exit 1.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/test_support.h"

namespace ciscal {
namespace {

using testing::HasSubstr;

std::string Accuracy(const std::string& args) {
  return std::string(CISCAL_ACCURACY) + " " + args;
}

constexpr char kSweep[] =
    "--sigmas=0,0.4 --outlier_fractions=0,0.25 --trials=9 --seed=5 "
    "--methods=algebraic_first_frame,sphere,ceres_pose_huber ";

TEST(AccuracyApp, MergedShardsGiveTheSingleRunsCsv) {
  TempDir dir;
  const std::string d = "'" + dir.path() + "/";
  const CommandResult single = RunCommand(
      Accuracy(kSweep + std::string("--threads=2 --out=") + d + "single.csv'"));
  ASSERT_EQ(single.exit_code, 0) << single.output();
  EXPECT_THAT(single.output(), HasSubstr("base seed 5"));
  for (int i = 0; i < 3; ++i) {
    const std::string n = std::to_string(i);
    const CommandResult shard = RunCommand(Accuracy(
        kSweep + std::string("--threads=1 --shard=") + n + "/3 --out=" + d +
        "s" + n + ".csv' --trials_out=" + d + "t" + n + ".csv'"));
    ASSERT_EQ(shard.exit_code, 0) << shard.output();
  }
  const CommandResult merge =
      RunCommand(Accuracy("--merge --out=" + d + "merged.csv' " + d +
                          "t2.csv' " + d + "t0.csv' " + d + "t1.csv'"));
  ASSERT_EQ(merge.exit_code, 0) << merge.output();
  const std::string expected = ReadFileToString(dir.path() + "/single.csv");
  EXPECT_THAT(expected,
              HasSubstr("method,sigma_mm,outlier_fraction,trials,failures,"
                        "post_rmse_mm,tip_rmse_mm,post_crlb_mm"));
  EXPECT_EQ(ReadFileToString(dir.path() + "/merged.csv"), expected);
  // A shard alone is not the whole run.
  EXPECT_NE(ReadFileToString(dir.path() + "/s0.csv"), expected);
}

TEST(AccuracyApp, ThreadCountDoesNotChangeTheCsv) {
  // The determinism across --threads, byte for byte, for the pivot and
  // the distortion sweeps.
  TempDir dir;
  const std::string d = "'" + dir.path() + "/";
  const std::string distortion =
      "--sweep=distortion --strengths=0,2 --sigmas=0.1 --trials=4 --seed=3 ";
  for (const std::string threads : {"1", "2"}) {
    ASSERT_EQ(RunCommand(Accuracy(kSweep + std::string("--threads=") + threads +
                                  " --out=" + d + "pivot" + threads + ".csv'"))
                  .exit_code,
              0);
    ASSERT_EQ(
        RunCommand(Accuracy(distortion + "--threads=" + threads +
                            " --out=" + d + "distortion" + threads + ".csv'"))
            .exit_code,
        0);
  }
  for (const char* sweep : {"pivot", "distortion"}) {
    SCOPED_TRACE(sweep);
    const std::string one =
        ReadFileToString(dir.path() + "/" + sweep + "1.csv");
    EXPECT_FALSE(one.empty());
    EXPECT_EQ(ReadFileToString(dir.path() + "/" + sweep + "2.csv"), one);
  }
}

TEST(AccuracyApp, BadFlagsAreReportedWithExitStatus1) {
  for (const char* args :
       {"--shard=3/3", "--shard=x", "--sigmas=0,-1", "--methods=nope",
        "--outlier_fractions=0.9", "--trials=0", "--sweep=other", "--merge",
        "--merge /nonexistent/trials.csv", "extra",
        "--sweep=distortion --strengths=1,-2", "--sweep=distortion --trials=0",
        "--sweep=distortion --sigmas=x", "--sweep=distortion extra"}) {
    const CommandResult run = RunCommand(Accuracy(args));
    EXPECT_EQ(run.exit_code, 1) << args << "\n" << run.output();
    EXPECT_THAT(run.output(), HasSubstr("error: ")) << args;
  }
}

TEST(PivotAccuracyApp, BadFlagsAreReportedWithExitStatus1) {
  // It ended in terminate ... InputError (exit 134) before it went through
  // AppMain.
  for (const char* args :
       {"--outlier_loss=bogus", "--pose_loss_scale=-1 --trials=1", "--trials=0",
        "extra"}) {
    const CommandResult run =
        RunCommand(std::string(CISCAL_PIVOT_ACCURACY) + " " + args);
    EXPECT_EQ(run.exit_code, 1) << args << "\n" << run.output();
    EXPECT_THAT(run.output(), HasSubstr("error: ")) << args;
  }
  const CommandResult bogus =
      RunCommand(std::string(CISCAL_PIVOT_ACCURACY) + " --outlier_loss=bogus");
  EXPECT_THAT(bogus.output(), HasSubstr("unknown loss 'bogus'; valid losses: "
                                        "trivial, huber"));
  const CommandResult run =
      RunCommand(std::string(CISCAL_PIVOT_ACCURACY) + " --trials=2 --seed=3");
  ASSERT_EQ(run.exit_code, 0) << run.output();
  EXPECT_THAT(run.output(), HasSubstr("seed 3, trials 0..1"));
  EXPECT_THAT(run.output(), HasSubstr("markers"));
}

TEST(AccuracyApp, RegistrationSweepWritesItsCsv) {
  TempDir dir;
  const CommandResult run = RunCommand(
      Accuracy("--sweep=registration --points=4,8 --sigmas=0.5 --trials=50 "
               "--out='" +
               dir.path() + "/reg.csv'"));
  ASSERT_EQ(run.exit_code, 0) << run.output();
  EXPECT_THAT(ReadFileToString(dir.path() + "/reg.csv"),
              HasSubstr("method,num_points,sigma_mm,trials,fre_rms_mm,"
                        "fre_predicted_mm,tre_rms_mm,tre_predicted_mm\nhorn,4,"
                        "0.5,50,"));
}

TEST(AccuracyApp, DistortionSweepWritesItsCsv) {
  TempDir dir;
  const CommandResult run = RunCommand(
      Accuracy("--sweep=distortion --strengths=2 --sigmas=0.1 --trials=2 "
               "--seed=9 --out='" +
               dir.path() + "/dist.csv'"));
  ASSERT_EQ(run.exit_code, 0) << run.output();
  EXPECT_THAT(run.output(), HasSubstr("base seed 9"));
  EXPECT_THAT(run.output(), HasSubstr("joint_corrected"));
  EXPECT_THAT(ReadFileToString(dir.path() + "/dist.csv"),
              HasSubstr("method,strength_mm,sigma_mm,trials,failures,"
                        "post_rmse_mm,"));
}

}  // namespace
}  // namespace ciscal
