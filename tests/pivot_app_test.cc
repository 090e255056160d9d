// pivot_app and compare_app as a user runs them.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <regex>

#include "core/pa1_io.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

using testing::HasSubstr;

// The 3 numbers of `"key": [x, y, z]` in a JSON text.
Vec3 JsonVec3(const std::string& json, const std::string& key) {
  const std::regex pattern("\"" + key +
                           "\": \\[([^,\\]]+), ([^,\\]]+), ([^,\\]]+)\\]");
  std::smatch match;
  if (!std::regex_search(json, match, pattern)) {
    ADD_FAILURE() << "no " << key << " in " << json;
    return Vec3::Constant(NAN);
  }
  return Vec3(std::stod(match[1]), std::stod(match[2]), std::stod(match[3]));
}

class PivotAppTest : public testing::Test {
 protected:
  void SetUp() override {
    root_ = dir_.path() + "/s";
    const CommandResult synth =
        RunCommand(std::string(CISCAL_SYNTH_APP) +
                   " --seed=5 --em_noise=0.3 --optical_noise=0.05"
                   " --pivot_frames=20 --out_root=" +
                   root_);
    ASSERT_EQ(synth.exit_code, 0) << synth.output();
    truth_ = ReadAuxiliary(root_ + "-auxilliary1.txt");
  }
  CommandResult Pivot(const std::string& args) const {
    return RunCommand(std::string(CISCAL_PIVOT_APP) + " " + args);
  }
  std::string Em() const { return "--empivot=" + root_ + "-empivot.txt"; }
  TempDir dir_;
  std::string root_;
  Auxiliary truth_;
};

TEST_F(PivotAppTest, JsonHasTheDocumentedFieldsForEveryMethod) {
  for (const std::string method :
       {"--method=horn", "--method=ceres --model=pose",
        "--method=ceres --model=markers --loss=huber --loss_scale=2"}) {
    SCOPED_TRACE(method);
    const CommandResult run = Pivot(Em() + " " + method + " --format=json");
    ASSERT_EQ(run.exit_code, 0) << run.output();
    const std::string& json = run.out;
    EXPECT_THAT(json, testing::StartsWith("{"));
    for (const char* key : {"\"method\"", "\"tip\"", "\"post\"", "\"rms_mm\"",
                            "\"post_sigma_mm\"", "\"rejected_frames\""}) {
      EXPECT_THAT(json, HasSubstr(key));
    }
    const Vec3 post = JsonVec3(json, "post");
    EXPECT_LT((post - *truth_.em_post_actual).norm(), 1.5);
    const Vec3 sigma = JsonVec3(json, "post_sigma_mm");
    EXPECT_GT(sigma.minCoeff(), 0.0);
    EXPECT_LT(sigma.maxCoeff(), 2.0);
  }
}

TEST_F(PivotAppTest, OpticalRecordingNeedsTheCalbody) {
  const std::string opt = "--optpivot=" + root_ + "-optpivot.txt";
  CommandResult run = Pivot(opt);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.output(), HasSubstr("--optpivot needs --calbody"));
  run = Pivot(opt + " --calbody=" + root_ + "-calbody.txt --format=json");
  ASSERT_EQ(run.exit_code, 0) << run.output();
  EXPECT_LT((JsonVec3(run.out, "post") - *truth_.opt_post_actual).norm(), 0.3);
}

TEST_F(PivotAppTest, TextReportHasTheQualityLine) {
  const CommandResult run = Pivot(Em());
  ASSERT_EQ(run.exit_code, 0) << run.output();
  EXPECT_THAT(run.output(), HasSubstr("frames used"));
  EXPECT_THAT(run.output(), HasSubstr("rotation spread"));
  EXPECT_THAT(run.output(), HasSubstr("post 95% radius"));
}

TEST_F(PivotAppTest, RefusesBadFlagsAndInputs) {
  const struct {
    std::string args;
    std::string message;
  } cases[] = {
      {"", "give exactly one recording"},
      {Em() + " --method=icp", "valid: horn, ceres"},
      {Em() + " --model=sphere", "valid: pose, markers"},
      {Em() + " --format=xml", "valid: text, json"},
      {Em() + " --loss=bogus", "tukey"},
      {Em() + " --loss=huber --loss_scale=-1", "scale"},
      {"--empivot=" + dir_.path() + "/missing.txt", "missing.txt: cannot open"},
      {Em() + " --min_rotation_deg=170", "too little rotation"},
      {Em() + " --min_rotation_deg=400", "between 0 and 180 degrees"},
      {Em() + " --min_rotation_deg=-5", "between 0 and 180 degrees, got -5"},
      {Em() + " --method=horn --min_rotation_deg=-5", "between 0 and 180"},
      {Em() + " --noise_sigma=-1", "noise sigma must be"},
      {Em() + " --max_iterations=0", "iteration limit must be >= 1"},
      {Em() + " --method=sphere --model=pose", "--model goes with"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    const CommandResult run = Pivot(c.args);
    EXPECT_EQ(run.exit_code, 1) << run.output();
    EXPECT_THAT(run.output(), HasSubstr(c.message));
  }
}

TEST_F(PivotAppTest, TruncatedFileNamesFileAndLine) {
  const std::string text = ReadFileToString(root_ + "-empivot.txt");
  const std::string cut =
      dir_.Write("cut-empivot.txt", text.substr(0, text.size() * 2 / 3));
  const CommandResult run = Pivot("--empivot=" + cut);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.output(), HasSubstr(cut + ":"));
}

TEST_F(PivotAppTest, PoseRecordingsInEveryFormat) {
  const std::string dir = CISCAL_POSE_DATA_DIR;
  for (const std::string file :
       {"pivot-matrices.txt", "pivot-matrices", "pivot.igs.mha", "pivot.csv"}) {
    SCOPED_TRACE(file);
    const CommandResult run =
        Pivot("--poses=" + dir + "/" + file +
              " --loss=huber --loss_scale=3 --format=json");
    ASSERT_EQ(run.exit_code, 0) << run.output();
    EXPECT_THAT(run.out, HasSubstr("\"model\": \"pose\""));
    // data/README.md: every fixture holds the same poses about (200, 200, 200).
    EXPECT_LT((JsonVec3(run.out, "post") - Vec3(200, 200, 200)).norm(), 1.0);
    EXPECT_THAT(run.out, HasSubstr("translation_spread_mm"));
  }
  const CommandResult text = Pivot("--poses=" + dir + "/pivot.igs.mha");
  EXPECT_THAT(text.output(), HasSubstr("2 of 20 frames skipped"));
  EXPECT_THAT(text.output(), HasSubstr("tool frame"));
}

TEST_F(PivotAppTest, PoseRecordingRefusals) {
  const std::string mha = std::string(CISCAL_POSE_DATA_DIR) + "/pivot.igs.mha";
  CommandResult run = Pivot("--poses=" + mha + " --model=markers");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.output(),
              HasSubstr("'markers' needs the raw marker positions"));
  run = Pivot("--poses=" + mha + " --min_rotation_deg=170");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.output(), HasSubstr("rotation"));
  run = Pivot("--poses=" + mha + " --transform=NeedleToReference");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.output(), HasSubstr("StylusToReference"));
  // A static recording: the same pose 10 times.
  std::string still;
  for (int i = 0; i < 10; ++i) {
    still += "1 0 0 10\n0 1 0 20\n0 0 1 30\n0 0 0 1\n\n";
  }
  run = Pivot("--poses=" + dir_.Write("still.txt", still));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.output(), HasSubstr("rotation"));
}

TEST_F(PivotAppTest, DistortionCorrectionOfAnEmRecording) {
  CommandResult run =
      Pivot(Em() + " --calreadings=" + root_ + "-calreadings.txt");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.output(), HasSubstr("--calreadings needs --calbody"));
  run = Pivot(Em() + " --calreadings=" + root_ + "-calreadings.txt --calbody=" +
              root_ + "-calbody.txt --format=json");
  ASSERT_EQ(run.exit_code, 0) << run.output();
  EXPECT_THAT(run.out, HasSubstr("Distortion fit on 8 frames"));
  // An undistorted set: the correction must not make the post worse.
  EXPECT_LT((JsonVec3(run.out, "post") - *truth_.em_post_actual).norm(), 1.5);
}

TEST_F(PivotAppTest, CompareAppTabulatesEveryMethodWithTheTruth) {
  const CommandResult run = RunCommand(std::string(CISCAL_COMPARE_APP) + " " +
                                       root_ + " --timing_runs=1");
  ASSERT_EQ(run.exit_code, 0) << run.output();
  EXPECT_THAT(run.output(), HasSubstr("EM probe"));
  EXPECT_THAT(run.output(), HasSubstr("optical probe"));
  EXPECT_THAT(run.output(), HasSubstr("EM probe, distortion-corrected"));
  EXPECT_THAT(run.output(), HasSubstr("error mm"));
  for (const char* row :
       {"horn (closed form)", "averaged", "sphere", "pose trivial",
        "pose tukey", "markers trivial", "markers cauchy"}) {
    EXPECT_THAT(run.output(), HasSubstr(row));
  }
}

// The registration is named where the closed form is: --registration=svd
// was labelled "Horn per frame" / "horn" although SVD ran.
TEST_F(PivotAppTest, SvdRegistrationIsLabelledSvdEverywhere) {
  CommandResult run = Pivot(Em() + " --method=horn --registration=svd");
  ASSERT_EQ(run.exit_code, 0) << run.output();
  EXPECT_THAT(run.out, HasSubstr("method   svd: closed form (SVD per frame, "
                                 "algebraic least-squares pivot)"));
  EXPECT_THAT(run.out, testing::Not(HasSubstr("Horn")));
  run = Pivot(Em() + " --method=horn --registration=svd --format=json");
  ASSERT_EQ(run.exit_code, 0) << run.output();
  EXPECT_THAT(run.out, HasSubstr("\"method\": \"svd\""));
  EXPECT_THAT(run.out, HasSubstr("\"registration\": \"svd\""));
  run = Pivot(Em() + " --method=horn");
  EXPECT_THAT(run.out, HasSubstr("method   horn: closed form (Horn per frame"));
  run = RunCommand(std::string(CISCAL_COMPARE_APP) + " " + Em() +
                   " --registration=svd --timing_runs=1 --losses=trivial");
  ASSERT_EQ(run.exit_code, 0) << run.output();
  EXPECT_THAT(run.out, HasSubstr("\nsvd (closed form) "));
  EXPECT_THAT(run.out, testing::Not(HasSubstr("horn")));
}

// Every registry method runs from pivot_app by its id, and compare_app
// runs the ones a pose recording allows.
TEST_F(PivotAppTest, EveryRegistryMethodRunsByItsId) {
  for (const char* id :
       {"algebraic", "averaged", "sphere", "pose", "markers"}) {
    SCOPED_TRACE(id);
    const CommandResult run =
        Pivot(Em() + " --method=" + id + " --format=json");
    ASSERT_EQ(run.exit_code, 0) << run.output();
    EXPECT_THAT(run.out, HasSubstr(std::string("\"model\": \"") + id));
    EXPECT_LT((JsonVec3(run.out, "post") - *truth_.em_post_actual).norm(), 1.5);
  }
  const std::string poses =
      "--poses=" + std::string(CISCAL_POSE_DATA_DIR) + "/pivot.csv";
  CommandResult run = Pivot(poses + " --method=sphere");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.output(), HasSubstr("'sphere' needs the raw marker"));
  run = RunCommand(std::string(CISCAL_COMPARE_APP) + " " + poses +
                   " --timing_runs=1 --losses=huber --loss_scale=3");
  ASSERT_EQ(run.exit_code, 0) << run.output();
  EXPECT_THAT(run.out, HasSubstr("pose huber"));
  EXPECT_THAT(run.out, testing::Not(HasSubstr("sphere")));
  EXPECT_THAT(run.out, testing::Not(HasSubstr("markers huber")));
}

}  // namespace
}  // namespace ciscal
