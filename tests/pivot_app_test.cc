// pivot_app and compare_app as a user runs them.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <regex>
#include <sstream>

#include "ciscal/core/pa1_io.h"
#include "ciscal/sim/synthetic.h"
#include "ciscal/solvers/methods/pivot_methods.h"
#include "tests/ndi_fixture.h"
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
      {Em() + " --method=icp", "valid: robust, horn, ceres"},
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
    // The default for a pose recording: the robust pose model.
    EXPECT_THAT(run.out, HasSubstr("\"model\": \"robust_pose\""));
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
              HasSubstr("'robust_markers' needs the raw marker positions"));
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
  EXPECT_THAT(run.out, HasSubstr("\"residual\": \"tip_post\""));
  run = Pivot(Em() + " --method=horn");
  EXPECT_THAT(run.out, HasSubstr("method   horn: closed form (Horn per frame"));
  EXPECT_THAT(run.out, HasSubstr("; tip-post RMS "));
  // The marker model's residual is named as such.
  run = Pivot(Em() + " --method=ceres --model=markers");
  EXPECT_THAT(run.out, HasSubstr("; marker RMS "));
  run = Pivot(Em() + " --method=ceres --model=markers --format=json");
  EXPECT_THAT(run.out, HasSubstr("\"residual\": \"marker\""));
  run = RunCommand(std::string(CISCAL_COMPARE_APP) + " " + Em() +
                   " --registration=svd --timing_runs=1 --losses=trivial");
  ASSERT_EQ(run.exit_code, 0) << run.output();
  EXPECT_THAT(run.out, HasSubstr("\nsvd (closed form) "));
  EXPECT_THAT(run.out, testing::Not(HasSubstr("horn")));
}

// --help shows the program's usage and own flags, not glog's; --helpfull
// everything; --version the project's version.
TEST_F(PivotAppTest, HelpShowsTheAppsOwnFlagsOnly) {
  for (const char* app :
       {CISCAL_PIVOT_APP, CISCAL_COMPARE_APP, CISCAL_PA1_APP}) {
    SCOPED_TRACE(app);
    CommandResult run = RunCommand(std::string(app) + " --help");
    EXPECT_EQ(run.exit_code, 0) << run.output();
    EXPECT_THAT(run.out, HasSubstr("Usage: "));
    EXPECT_THAT(run.out, HasSubstr("-registration ("));
    EXPECT_THAT(run.out, testing::Not(HasSubstr("logtostderr")));
    EXPECT_THAT(run.out, testing::Not(HasSubstr("-flagfile")));
    run = RunCommand(std::string(app) + " --helpfull");
    EXPECT_THAT(run.out, HasSubstr("logtostderr"));
    run = RunCommand(std::string(app) + " --version");
    EXPECT_EQ(run.exit_code, 0);
    EXPECT_THAT(run.out,
                testing::MatchesRegex(".* version [0-9]+\\.[0-9]+\\.[0-9]+\n"));
  }
  EXPECT_THAT(Pivot("--help").out, HasSubstr("-method ("));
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

// ---- tracker exports: --tool, the marker model on NDI data,
// --output in every format.

// An NDI ToolTracker file of a synthetic pivot recording (seed 31, 0.1 mm
// marker noise): tool 2 pivots, tool 1 (a reference) stands still; tool 2
// is lost in frames 3 and 7, and tracked without its marker 2 in frames 5
// and 11.
class PivotAppExportsTest : public testing::Test {
 protected:
  void SetUp() override {
    Rng rng(31);
    PivotScenario scenario;
    scenario.num_frames = 20;
    scenario.noise_sigma_mm = 0.1;
    truth_ = GeneratePivotRecording(scenario, &rng);
    const int width = 120;
    std::string text = NdiHeaderRow(2, width);
    for (int k = 0; k < scenario.num_frames; ++k) {
      std::string row = "2," + NdiToolFields(kNdiTool1, 100 + k, true, 0);
      if (k == 3 || k == 7) {
        row += "," + NdiToolFields(kNdiTool2, 100 + k, false);
      } else {
        const Rigid3& pose = truth_.poses[k];
        Eigen::Quaterniond q(pose.linear());
        char buffer[256];
        std::snprintf(buffer, sizeof(buffer),
                      ",%s,%d,1,OK,%.7f,%.7f,%.7f,%.7f,%.3f,%.3f,%.3f,0.1,%d",
                      kNdiTool2, 100 + k, q.w(), q.x(), q.y(), q.z(),
                      pose.translation().x(), pose.translation().y(),
                      pose.translation().z(), truth_.frames[k].size());
        row += buffer;
        for (int j = 0; j < truth_.frames[k].size(); ++j) {
          const Vec3 p = truth_.frames[k].point(j);
          std::snprintf(buffer, sizeof(buffer), ",OK,%.3f,%.3f,%.3f", p.x(),
                        p.y(), p.z());
          row += (k == 5 || k == 11) && j == 1
                     ? std::string(",Missing,") + kNdiLost + "," + kNdiLost +
                           "," + kNdiLost
                     : std::string(buffer);
        }
      }
      text += NdiPadded(row, width);
    }
    path_ = dir_.Write("tool tracker.csv", text);
  }
  CommandResult Pivot(const std::string& args) const {
    return RunCommand(std::string(CISCAL_PIVOT_APP) + " --poses='" + path_ +
                      "' " + args);
  }
  TempDir dir_;
  SyntheticPivot truth_;
  std::string path_;
};

TEST_F(PivotAppExportsTest, ChoosesTheToolAndCountsTheLostRows) {
  CommandResult run = Pivot("");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("the file holds 2 tools"));
  run = Pivot("--tool=34800042 --format=json");
  ASSERT_EQ(run.exit_code, 0) << run.output();
  EXPECT_LT((JsonVec3(run.out, "post") - truth_.post).norm(), 0.5);
  EXPECT_LT((JsonVec3(run.out, "tip") - truth_.tip).norm(), 0.5);
  EXPECT_THAT(run.out, HasSubstr("2 of 20 frames skipped: 2 State Too Few "
                                 "Markers"));
  run = Pivot("--tool='Port 3'");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("no tool matches \"Port"));
}

TEST_F(PivotAppExportsTest,
       MarkerModelOnToolTrackerMarkersGivesTheToolFrameTip) {
  const CommandResult run =
      Pivot("--tool='Port 2' --model=markers --format=json");
  ASSERT_EQ(run.exit_code, 0) << run.output();
  EXPECT_THAT(run.out, HasSubstr("\"model\": \"robust_markers\""));
  // Frames 5 and 11 lack a marker: the marker model runs on the other 16.
  EXPECT_THAT(run.out,
              HasSubstr("the marker model leaves out 2 of 18 tracked frames, "
                        "whose markers were not all seen (frame 105 has "
                        "marker 2 in State Missing, ...)"));
  EXPECT_LT((JsonVec3(run.out, "post") - truth_.post).norm(), 0.5);
  // The tip in the tool frame of the tracker's poses, not the model's own.
  EXPECT_LT((JsonVec3(run.out, "tip") - truth_.tip).norm(), 0.5);
}

// Each --output format read back (as the calibration_writers_test readers
// do, here only the numbers that carry the tip).
TEST_F(PivotAppExportsTest, OutputInEveryFormatHoldsTheTip) {
  const CommandResult json = Pivot("--tool='Port 2' --format=json");
  ASSERT_EQ(json.exit_code, 0) << json.output();
  const Vec3 tip = JsonVec3(json.out, "tip");
  for (const std::string name : {"tip.xml", "tip.tfm", "tip.txt", "tip.json"}) {
    SCOPED_TRACE(name);
    const std::string out = dir_.path() + "/" + name;
    const CommandResult run =
        Pivot("--tool='Port 2' --output='" + out + "' --from_frame=NeedleTip");
    ASSERT_EQ(run.exit_code, 0) << run.output();
    EXPECT_THAT(run.err, HasSubstr("calibration written to " + out));
    const std::string text = ReadFileToString(out);
    if (name == "tip.json") {
      EXPECT_LT((JsonVec3(text, "tip") - tip).norm(), 1e-6);
    } else if (name == "tip.xml") {
      EXPECT_THAT(text,
                  HasSubstr("<Transform From=\"NeedleTip\" To=\"Stylus\""));
    } else if (name == "tip.tfm") {
      EXPECT_THAT(text, HasSubstr("Transform: AffineTransform_double_3_3"));
    } else {
      std::istringstream rows(text);
      double m[16];
      for (double& v : m) rows >> v;
      EXPECT_LT((Vec3(m[3], m[7], m[11]) - tip).norm(), 1e-6);
    }
  }
}

TEST_F(PivotAppExportsTest,
       OutputNeverOverwritesAnInputAndBadFormatsFailEarly) {
  const std::string before = ReadFileToString(path_);
  CommandResult run =
      Pivot("--tool='Port 2' --output='" + path_ + "' --output_format=matrix");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("is an input of this run"));
  EXPECT_EQ(ReadFileToString(path_), before);
  run = Pivot("--tool='Port 2' --output='" + dir_.path() + "/tip.h5'");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("cannot tell the output format"));
  run = Pivot("--tool='Port 2' --output='" + dir_.path() +
              "/tip.txt' --output_format=slicer");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("unknown output format \"slicer\""));
  EXPECT_FALSE(PathExists(dir_.path() + "/tip.txt"));
  run = Pivot("--tool='Port 2' --output='" + dir_.path() +
              "/tip.xml' --to_frame='stylus tool'");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("expected a PLUS coordinate frame name"));
}

}  // namespace
}  // namespace ciscal
