// pa2_app as a user runs it: files written all or none, messages, and the
// course's unknown sets.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ciscal/core/pa2_io.h"
#include "ciscal/sim/synthetic_pa2.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

using testing::HasSubstr;

std::string Pa2App(const std::string& args) {
  return std::string(CISCAL_PA2_APP) + " " + args;
}

class Pa2AppTest : public testing::Test {
 protected:
  void SetUp() override {
    RunCommand("mkdir -p '" + dir_.path() + "/my set'");
    root_ = dir_.path() + "/my set/s";  // a path with a space
    Pa2Scenario scenario;
    scenario.pa1.num_cal_frames = 12;
    scenario.pa1.em_noise_mm = 0.1;
    Rng rng(5);
    data_ = GeneratePa2Dataset(scenario, &rng);
    WritePa2Dataset(root_, data_);
  }
  std::string Run(const std::string& out, const std::string& flags = "") {
    return "'" + root_ + "' --output_dir='" + out + "' --budget_trials=40 " +
           flags;
  }
  TempDir dir_;
  std::string root_;
  Pa2Dataset data_;
};

TEST_F(Pa2AppTest, WritesBothOutputsAndTheReport) {
  const std::string out = dir_.path() + "/out dir";
  const CommandResult run = RunCommand(Pa2App(Run(out)));
  ASSERT_EQ(run.exit_code, 0) << run.output();
  EXPECT_THAT(run.out, HasSubstr("Registration EM -> CT: FRE RMS"));
  EXPECT_THAT(run.out, HasSubstr("Against the expected output2"));
  EXPECT_THAT(run.out, HasSubstr("Against the true CT positions"));
  const PointCloud written = ReadOutput2(out + "/s-output2.txt");
  ASSERT_EQ(written.size(), data_.output2.size());
  // 0.1 mm marker noise: the tips land within a millimetre of the truth.
  EXPECT_LT(ComparePoints(written.points(), data_.output2.points()).max, 1.0);
  EXPECT_TRUE(PathExists(out + "/s-output1.txt"));
  const std::string json = ReadFileToString(out + "/s-report.json");
  EXPECT_THAT(json, HasSubstr("\"radius_95_mm\": {\"distortion_fit\": "));
  EXPECT_THAT(json, HasSubstr("\"error_vs_truth_mm\": "));
}

// With --output_dir the set's own folder, the outputs would replace the
// course's expected output1 and output2 (this set has the second): refused,
// the references kept.
TEST_F(Pa2AppTest, RefusesToOverwriteTheReferenceOutputs) {
  const std::string output2 = ReadFileToString(root_ + "-output2.txt");
  const CommandResult run = RunCommand(Pa2App(Run(dir_.path() + "/my set/./")));
  EXPECT_EQ(run.exit_code, 1) << run.output();
  EXPECT_THAT(run.err, HasSubstr("would overwrite the data set's output1"));
  EXPECT_EQ(ReadFileToString(root_ + "-output2.txt"), output2);
  EXPECT_FALSE(PathExists(root_ + "-output1.txt"));
  EXPECT_FALSE(PathExists(root_ + "-report.json"));
}

TEST_F(Pa2AppTest, SameSeedSameFiles) {
  const std::string a = dir_.path() + "/a", b = dir_.path() + "/b";
  ASSERT_EQ(RunCommand(Pa2App(Run(a))).exit_code, 0);
  ASSERT_EQ(RunCommand(Pa2App(Run(b))).exit_code, 0);
  for (const char* file :
       {"/s-output1.txt", "/s-output2.txt", "/s-report.json"}) {
    EXPECT_EQ(ReadFileToString(a + file), ReadFileToString(b + file)) << file;
  }
}

TEST_F(Pa2AppTest, BadInputWritesNeitherOutput) {
  dir_.Write("my set/s-EM-nav.txt", "6, 4, s-EM-nav.txt\n1, 2, 3\n");
  const std::string out = dir_.path() + "/out";
  const CommandResult run = RunCommand(Pa2App(Run(out)));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("s-EM-nav.txt:2: the header announces 24 "
                                 "point lines"));
  EXPECT_FALSE(PathExists(out + "/s-output1.txt"));
  EXPECT_FALSE(PathExists(out + "/s-output2.txt"));
}

TEST_F(Pa2AppTest, InconsistentCountsAreRefused) {
  std::vector<PointCloud> frames = data_.em_nav;
  for (PointCloud& frame : frames) {
    frame = PointCloud(frame.points().leftCols(5));
  }
  WriteEmNav(root_ + "-EM-nav.txt", frames);
  const CommandResult run = RunCommand(Pa2App(Run(dir_.path() + "/out")));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("s-EM-nav.txt:1: inconsistent data set: N_G "
                                 "is 5 but the empivot has 6"));
}

TEST_F(Pa2AppTest, AnOutputThatCannotBeWrittenLeavesNeither) {
  const std::string out = dir_.path() + "/out";
  RunCommand("mkdir -p '" + out + "/s-output2.txt'");  // a folder in the way
  const CommandResult run = RunCommand(Pa2App(Run(out)));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("s-output2.txt: cannot write file"));
  EXPECT_FALSE(PathExists(out + "/s-output1.txt"));
}

TEST_F(Pa2AppTest, BadOptionsAreRefused) {
  for (const auto& [flags, says] :
       std::vector<std::pair<std::string, std::string>>{
           {"--pivot_method=nope", "unknown pivot method 'nope'"},
           {"--distortion_max_degree=9", "distortion degrees must satisfy"},
           {"--budget_trials=3", "error budget trials must be between 20"},
           {"--loss=nope", "nope"}}) {
    const CommandResult run = RunCommand(Pa2App(Run(dir_.path(), flags)));
    EXPECT_EQ(run.exit_code, 1) << flags;
    EXPECT_THAT(run.err, HasSubstr(says)) << flags;
  }
}

// compare_app on a PA2 set: every variant's row, errors against the truth.
TEST_F(Pa2AppTest, CompareAppTakesPa2Sets) {
  const CommandResult run =
      RunCommand(std::string(CISCAL_COMPARE_APP) + " '" + root_ +
                 "' --pa2 --losses=trivial,cauchy --loss_scale=2");
  ASSERT_EQ(run.exit_code, 0) << run.output();
  for (const char* row :
       {"course recipe (correction<=5, algebraic)", "algebraic", "pose trivial",
        "pose cauchy", "markers trivial", "markers cauchy",
        "the course's output2"}) {
    EXPECT_THAT(run.out, HasSubstr(row));
  }
  EXPECT_THAT(run.out, HasSubstr("vs truth"));
}

// Done-when: the unknown sets g-j run and write both outputs.
TEST(Pa2AppCourseTest, UnknownSetsWriteBothOutputs) {
  const std::string data = Pa2DataDir();
  if (data.empty()) GTEST_SKIP() << "PA2 data not found (CISCAL_PA2_DATA_DIR)";
  TempDir out;
  for (const char* set : {"g", "h", "i", "j"}) {
    const std::string name = std::string("pa2-unknown-") + set;
    const CommandResult run =
        RunCommand(Pa2App("'" + data + "/" + name + "' --output_dir='" +
                          out.path() + "' --budget_trials=40"));
    ASSERT_EQ(run.exit_code, 0) << run.output();
    EXPECT_EQ(ReadOutput2(out.path() + "/" + name + "-output2.txt").size(),
              ReadEmNav(data + "/" + name + "-EM-nav.txt").size());
    EXPECT_EQ(
        ReadOutput1(out.path() + "/" + name + "-output1.txt").c_expected.size(),
        125u);
  }
}

}  // namespace
}  // namespace ciscal
