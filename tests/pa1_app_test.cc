// pa1_app and synth_app as a user runs them: exit codes, messages, files.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/pa1_io.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

using testing::HasSubstr;

struct RunResult {
  int exit_code;
  std::string output;  // stdout and stderr
};

RunResult RunMerged(const std::string& command) {
  const CommandResult result = RunCommand(command);
  return {result.exit_code, result.out + result.err};
}

class Pa1AppTest : public testing::Test {
 protected:
  void SetUp() override {
    root_ = dir_.path() + "/my set/s";  // a path with a space
    RunMerged("mkdir -p '" + dir_.path() + "/my set'");
    const RunResult synth =
        RunMerged(std::string(CISCAL_SYNTH_APP) +
                  " --seed=3 --em_noise=0.1 --out_root='" + root_ + "'");
    ASSERT_EQ(synth.exit_code, 0) << synth.output;
  }
  std::string Pa1App(const std::string& args) const {
    return std::string(CISCAL_PA1_APP) + " " + args;
  }
  TempDir dir_;
  std::string root_;
};

TEST_F(Pa1AppTest, WritesOutputAndReportsAgainstExpected) {
  const std::string out = dir_.path() + "/out dir";
  const RunResult run =
      RunMerged(Pa1App("'" + root_ + "' --output_dir='" + out + "'"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("Against the expected output1"));
  EXPECT_THAT(run.output, HasSubstr("vs true post"));
  const Output1 written = ReadOutput1(out + "/s-output1.txt");
  const Output1 truth = ReadOutput1(root_ + "-output1.txt");
  EXPECT_LT((written.em_post - truth.em_post).norm(), 0.5);
  EXPECT_LT((written.opt_post - truth.opt_post).norm(), 0.05);
}

TEST_F(Pa1AppTest, SvdRegistrationGivesTheSameFile) {
  const std::string a = dir_.path() + "/a", b = dir_.path() + "/b";
  ASSERT_EQ(RunMerged(Pa1App("'" + root_ + "' --output_dir=" + a)).exit_code,
            0);
  ASSERT_EQ(
      RunMerged(Pa1App("'" + root_ + "' --registration=svd --output_dir=" + b))
          .exit_code,
      0);
  EXPECT_EQ(ReadFileToString(a + "/s-output1.txt"),
            ReadFileToString(b + "/s-output1.txt"));
}

TEST_F(Pa1AppTest, BadInputExitsOneWithMessageAndNoOutput) {
  // Truncate the EM pivot file.
  const std::string empivot = root_ + "-empivot.txt";
  const std::string text = ReadFileToString(empivot);
  dir_.Write("my set/s-empivot.txt", text.substr(0, text.size() / 2));
  const std::string out = dir_.path() + "/out";
  const RunResult run =
      RunMerged(Pa1App("'" + root_ + "' --output_dir=" + out));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.output, HasSubstr("error: " + empivot + ":"));
  EXPECT_THAT(run.output, HasSubstr("truncated"));
  EXPECT_FALSE(PathExists(out + "/s-output1.txt"));
}

TEST_F(Pa1AppTest, MissingFileRootAndBadFlags) {
  RunResult run = RunMerged(Pa1App(dir_.path() + "/nothing"));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.output, HasSubstr("nothing-calbody.txt: cannot open"));
  run = RunMerged(Pa1App("'" + root_ + "' --registration=icp"));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.output, HasSubstr("valid: horn, svd"));
  run = RunMerged(Pa1App(""));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.output, HasSubstr("expected one file root"));
}

TEST_F(Pa1AppTest, HelpExplainsTheFlags) {
  const RunResult run = RunMerged(Pa1App("--helpshort"));
  EXPECT_THAT(run.output, HasSubstr("-output_dir"));
  EXPECT_THAT(run.output, HasSubstr("-registration"));
}

}  // namespace
}  // namespace ciscal
