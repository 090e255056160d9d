// pa1_app and synth_app as a user runs them: exit codes, messages, files.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ciscal/core/pa1_io.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

using testing::HasSubstr;

class Pa1AppTest : public testing::Test {
 protected:
  void SetUp() override {
    root_ = dir_.path() + "/my set/s";  // a path with a space
    RunCommand("mkdir -p '" + dir_.path() + "/my set'");
    const CommandResult synth =
        RunCommand(std::string(CISCAL_SYNTH_APP) +
                   " --seed=3 --em_noise=0.1 --out_root='" + root_ + "'");
    ASSERT_EQ(synth.exit_code, 0) << synth.output();
  }
  std::string Pa1App(const std::string& args) const {
    return std::string(CISCAL_PA1_APP) + " " + args;
  }
  TempDir dir_;
  std::string root_;
};

TEST_F(Pa1AppTest, WritesOutputAndReportsAgainstExpected) {
  const std::string out = dir_.path() + "/out dir";
  const CommandResult run =
      RunCommand(Pa1App("'" + root_ + "' --output_dir='" + out + "'"));
  ASSERT_EQ(run.exit_code, 0) << run.output();
  EXPECT_THAT(run.output(), HasSubstr("Against the expected output1"));
  EXPECT_THAT(run.output(), HasSubstr("vs true post"));
  const Output1 written = ReadOutput1(out + "/s-output1.txt");
  const Output1 truth = ReadOutput1(root_ + "-output1.txt");
  EXPECT_LT((written.em_post - truth.em_post).norm(), 0.5);
  EXPECT_LT((written.opt_post - truth.opt_post).norm(), 0.05);
}

TEST_F(Pa1AppTest, SvdRegistrationGivesTheSameFile) {
  const std::string a = dir_.path() + "/a", b = dir_.path() + "/b";
  ASSERT_EQ(RunCommand(Pa1App("'" + root_ + "' --output_dir=" + a)).exit_code,
            0);
  ASSERT_EQ(
      RunCommand(Pa1App("'" + root_ + "' --registration=svd --output_dir=" + b))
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
  const CommandResult run =
      RunCommand(Pa1App("'" + root_ + "' --output_dir=" + out));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.output(), HasSubstr("error: " + empivot + ":"));
  EXPECT_THAT(run.output(), HasSubstr("truncated"));
  EXPECT_FALSE(PathExists(out + "/s-output1.txt"));
}

TEST_F(Pa1AppTest, MissingFileRootAndBadFlags) {
  CommandResult run = RunCommand(Pa1App(dir_.path() + "/nothing"));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.output(), HasSubstr("nothing-calbody.txt: cannot open"));
  run = RunCommand(Pa1App("'" + root_ + "' --registration=icp"));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.output(), HasSubstr("valid: horn, svd"));
  run = RunCommand(Pa1App(""));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.output(), HasSubstr("expected one file root"));
}

TEST_F(Pa1AppTest, CorrectDistortionReportsTheFitAndBothPosts) {
  const std::string out = dir_.path() + "/out";
  const CommandResult run = RunCommand(
      Pa1App("'" + root_ + "' --correct_distortion --output_dir=" + out));
  ASSERT_EQ(run.exit_code, 0) << run.output();
  EXPECT_THAT(run.output(), HasSubstr("EM probe      post"));
  EXPECT_THAT(run.output(), HasSubstr("EM corrected  post"));
  EXPECT_THAT(run.output(),
              HasSubstr("Distortion fit on 8 frames, 216 points"));
  EXPECT_THAT(run.output(), HasSubstr("cross-validated"));
  EXPECT_THAT(run.output(), HasSubstr("EM corrected  vs true post"));
  EXPECT_TRUE(PathExists(out + "/s-output1.txt"));
}

TEST_F(Pa1AppTest, CorrectDistortionRefusesTooFewFramesAndBadDegree) {
  const std::string few = dir_.path() + "/few";
  ASSERT_EQ(RunCommand(std::string(CISCAL_SYNTH_APP) +
                       " --cal_frames=2 --out_root=" + few)
                .exit_code,
            0);
  const std::string out = dir_.path() + "/out";
  CommandResult run =
      RunCommand(Pa1App(few + " --correct_distortion --output_dir=" + out));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.output(),
              HasSubstr("error: distortion fit needs at least 3 calibration "
                        "frames"));
  EXPECT_FALSE(PathExists(out + "/few-output1.txt"));
  run = RunCommand(
      Pa1App("'" + root_ + "' --correct_distortion --distortion_max_degree=0"));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.output(), HasSubstr("between 1 and 8, got 0"));
  // Without the flag two frames are enough, as before.
  run = RunCommand(Pa1App(few + " --output_dir=" + out));
  EXPECT_EQ(run.exit_code, 0) << run.output();
  EXPECT_THAT(run.output(), testing::Not(HasSubstr("EM corrected")));
}

TEST(Pa1AppCourseTest, CorrectDistortionWritesTheCorrectedEmPost) {
  const std::string data = CourseDataDir();
  if (data.empty()) GTEST_SKIP() << "course data not found (CISCAL_DATA_DIR)";
  const std::string root = data + "/pa1-debug-c";
  const Vec3 truth =
      ReadAuxiliary(root + "-auxilliary1.txt").em_post_actual.value();
  TempDir dir;
  const std::string plain = dir.path() + "/plain",
                    fixed = dir.path() + "/fixed";
  CommandResult run = RunCommand(std::string(CISCAL_PA1_APP) + " " + root +
                                 " --output_dir=" + plain);
  ASSERT_EQ(run.exit_code, 0) << run.output();
  run = RunCommand(std::string(CISCAL_PA1_APP) + " " + root +
                   " --correct_distortion --output_dir=" + fixed);
  ASSERT_EQ(run.exit_code, 0) << run.output();
  // The extrapolated markers are reported once, by the app, not also logged.
  const std::string outside = "outside the calibration volume: 71 of 72";
  EXPECT_THAT(run.output(), HasSubstr(outside));
  EXPECT_EQ(run.output().find(outside), run.output().rfind(outside));
  EXPECT_THAT(run.output(), testing::Not(HasSubstr("WARNING")));
  const Output1 uncorrected = ReadOutput1(plain + "/pa1-debug-c-output1.txt");
  const Output1 corrected = ReadOutput1(fixed + "/pa1-debug-c-output1.txt");
  EXPECT_GT((uncorrected.em_post - truth).norm(), 3.0);
  EXPECT_LT((corrected.em_post - truth).norm(), 1.0);
  // The rest of the file does not depend on the EM correction.
  EXPECT_EQ(corrected.opt_post, uncorrected.opt_post);
  EXPECT_EQ(corrected.c_expected[0].points(),
            uncorrected.c_expected[0].points());
}

TEST_F(Pa1AppTest, HelpExplainsTheFlags) {
  const CommandResult run = RunCommand(Pa1App("--helpshort"));
  EXPECT_THAT(run.output(), HasSubstr("-output_dir"));
  EXPECT_THAT(run.output(), HasSubstr("-registration"));
  EXPECT_THAT(run.output(), HasSubstr("-correct_distortion"));
}

}  // namespace
}  // namespace ciscal
