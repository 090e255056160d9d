// Determinism: the same inputs and seed give byte-identical output files,
// from run to run and process to process. The one program with --threads,
// bench/accuracy, is checked across thread counts in accuracy_app_test.cc.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "ciscal/pa1/pa1_pipeline.h"
#include "ciscal/sim/synthetic.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

const std::vector<std::string> kKinds = {
    "calbody", "calreadings", "empivot", "optpivot", "output1", "auxilliary1"};

std::string SynthApp(const std::string& root, const std::string& flags) {
  return std::string(CISCAL_SYNTH_APP) + " --out_root='" + root + "' " + flags;
}

std::string Pa1App(const std::string& root, const std::string& out_dir,
                   const std::string& flags = "") {
  return std::string(CISCAL_PA1_APP) + " '" + root + "' --output_dir='" +
         out_dir + "' " + flags;
}

// The data/synth-a set, as data/README.md says it was made.
constexpr char kSynthAFlags[] =
    "--seed=2026 --em_noise=0.2 --optical_noise=0.05";

TEST(Determinism, SynthAppRegeneratesTheCommittedSetByteForByte) {
  TempDir dir;
  const std::string root = dir.path() + "/synth-a";
  ASSERT_EQ(RunCommand(SynthApp(root, kSynthAFlags)).exit_code, 0);
  for (const std::string& kind : kKinds) {
    SCOPED_TRACE(kind);
    EXPECT_EQ(ReadFileToString(root + "-" + kind + ".txt"),
              ReadFileToString(std::string(CISCAL_SOURCE_DIR) +
                               "/data/synth-a-" + kind + ".txt"));
  }
}

TEST(Determinism, SynthAppSameSeedSameFilesOtherSeedOtherFiles) {
  TempDir dir;
  std::filesystem::create_directories(dir.path() + "/a");
  std::filesystem::create_directories(dir.path() + "/b");
  std::filesystem::create_directories(dir.path() + "/c");
  const std::string flags = "--seed=9 --em_noise=0.3 --pivot_frames=20";
  ASSERT_EQ(RunCommand(SynthApp(dir.path() + "/a/s", flags)).exit_code, 0);
  ASSERT_EQ(RunCommand(SynthApp(dir.path() + "/b/s", flags)).exit_code, 0);
  ASSERT_EQ(RunCommand(SynthApp(dir.path() + "/c/s",
                                "--seed=10 --em_noise=0.3 --pivot_frames=20"))
                .exit_code,
            0);
  for (const std::string& kind : kKinds) {
    SCOPED_TRACE(kind);
    const std::string name = "/s-" + kind + ".txt";
    EXPECT_EQ(ReadFileToString(dir.path() + "/a" + name),
              ReadFileToString(dir.path() + "/b" + name));
    // The calibration body's geometry is fixed; everything else is drawn.
    if (kind != "calbody") {
      EXPECT_NE(ReadFileToString(dir.path() + "/a" + name),
                ReadFileToString(dir.path() + "/c" + name));
    }
  }
}

TEST(Determinism, Pa1AppSameInputSameOutputAcrossRuns) {
  const std::string root = std::string(CISCAL_SOURCE_DIR) + "/data/synth-a";
  TempDir dir;
  std::string first;
  for (int run = 0; run < 3; ++run) {
    const std::string out = dir.path() + "/run " + std::to_string(run);
    ASSERT_EQ(RunCommand(Pa1App(root, out)).exit_code, 0);
    const std::string text = ReadFileToString(out + "/synth-a-output1.txt");
    if (run == 0) first = text;
    EXPECT_EQ(text, first) << "run " << run;
  }
  // Horn and SVD registration agree to far below the file's two decimals.
  const std::string svd = dir.path() + "/svd";
  ASSERT_EQ(RunCommand(Pa1App(root, svd, "--registration=svd")).exit_code, 0);
  EXPECT_EQ(ReadFileToString(svd + "/synth-a-output1.txt"), first);
}

TEST(Determinism, LibraryGivesBitIdenticalResultsInOneProcess) {
  const auto run = [] {
    Rng rng(123);
    Pa1Scenario scenario;
    scenario.em_noise_mm = 0.5;
    const Pa1Dataset data = GeneratePa1Dataset(scenario, &rng);
    return RunPa1(
        Pa1Input{data.calbody, data.calreadings, data.empivot, data.optpivot});
  };
  const Pa1Result a = run(), b = run();
  // Exact equality on purpose: nothing random or order-dependent may leak in.
  EXPECT_EQ(a.output.em_post, b.output.em_post);
  EXPECT_EQ(a.output.opt_post, b.output.opt_post);
  ASSERT_EQ(a.output.c_expected.size(), b.output.c_expected.size());
  for (size_t k = 0; k < a.output.c_expected.size(); ++k) {
    EXPECT_EQ(a.output.c_expected[k].points(), b.output.c_expected[k].points());
  }
  EXPECT_EQ(a.em_pivot.frame_residuals_mm, b.em_pivot.frame_residuals_mm);
}

}  // namespace
}  // namespace ciscal
