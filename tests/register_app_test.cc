// register_app as a user runs it: the transform against Horn and SVD on
// noise-free files, the report's figures, --output, and its refusals (exit
// status 1, one line, no output file).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "ciscal/core/json_reader.h"
#include "ciscal/core/point_list_io.h"
#include "ciscal/sim/synthetic_landmarks.h"
#include "ciscal/solvers/registration/horn_registration.h"
#include "ciscal/solvers/registration/svd_registration.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

using testing::HasSubstr;
using testing::StartsWith;

const std::string kApp = CISCAL_REGISTER_APP;

CommandResult Register(const std::string& flags) {
  return RunCommand(kApp + " " + flags);
}

// The JSON report of a run, parsed.
JsonValue ParseReport(const TempDir& dir, const std::string& out) {
  return ReadJsonFile(dir.Write("report.json", out));
}

Eigen::Matrix4d JsonMatrix4(const JsonValue& report) {
  const JsonValue* m = report.Find("moving_to_fixed");
  Eigen::Matrix4d result;
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 4; ++col) {
      result(row, col) = m->items.at(row).items.at(col).number;
    }
  }
  return result;
}

// A noise-free landmark problem, written as a labelled CSV (moving) and a
// Slicer markups JSON (fixed, LPS in the file).
struct NoiseFreeFiles {
  explicit NoiseFreeFiles(const TempDir& dir) {
    LandmarkScenario scenario;
    scenario.model_sigma_mm = Vec3::Zero();
    scenario.digitizer_sigma_mm = 0.0;
    Rng rng(77);
    problem = GenerateLandmarkProblem(scenario, &rng);
    PointList m, f, t;
    m.points = problem.moving;
    m.labels = problem.labels;
    f.points = problem.fixed;
    f.labels = problem.labels;
    t.points = problem.targets;
    moving =
        dir.Write("tracker.csv", FormatPointList(PointListFormat::kCsv, m));
    fixed = dir.Write("model.mrk.json",
                      FormatPointList(PointListFormat::kSlicerMarkupsJson, f));
    targets =
        dir.Write("targets.csv", FormatPointList(PointListFormat::kCsv, t));
  }
  std::string Flags() const {
    return "--moving='" + moving + "' --fixed='" + fixed + "'";
  }
  LandmarkProblem problem;
  std::string moving, fixed, targets;
};

TEST(RegisterApp, NoiseFreeReproducesHornAndSvdTo1e9) {
  TempDir dir;
  const NoiseFreeFiles files(dir);
  for (const std::string method : {"horn", "svd"}) {
    const CommandResult run = Register(files.Flags() + " --format=json " +
                                       "--registration=" + method);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const JsonValue report = ParseReport(dir, run.out);
    const Eigen::Matrix4d m = JsonMatrix4(report);
    const Rigid3 closed =
        method == "horn"
            ? RegisterHorn(files.problem.moving, files.problem.fixed)
            : RegisterSvd(files.problem.moving, files.problem.fixed);
    EXPECT_LT((m - closed.matrix()).cwiseAbs().maxCoeff(), 1e-9) << method;
    EXPECT_LT(
        (m - files.problem.moving_to_fixed.matrix()).cwiseAbs().maxCoeff(),
        1e-9)
        << method;
    EXPECT_LT(report.Find("fre_rms_mm")->number, 1e-9);
    EXPECT_EQ(report.Find("pairing")->string, "label");
    EXPECT_EQ(report.Find("registration")->string, method);
  }
}

TEST(RegisterApp, ReportsResidualsLeaveOneOutAndTargets) {
  TempDir dir;
  const std::string out = dir.path() + "/synth";
  ASSERT_EQ(RunCommand(std::string(CISCAL_SYNTH_LANDMARKS_APP) +
                       " --out_dir='" + out + "' --seed=13")
                .exit_code,
            0);
  const std::string flags = "--moving='" + out + "/tracker.csv' --fixed='" +
                            out + "/model.mrk.json' --targets='" + out +
                            "/targets.csv' --covariances='" + out +
                            "/fle.csv' --refine";
  const CommandResult json = Register(flags + " --format=json");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const JsonValue report = ParseReport(dir, json.out);
  EXPECT_EQ(report.Find("residuals_mm")->items.size(), 8u);
  EXPECT_EQ(report.Find("leave_one_out_mm")->items.size(), 8u);
  EXPECT_TRUE(report.Find("weighted")->boolean);
  const JsonValue& targets = *report.Find("targets");
  ASSERT_EQ(targets.items.size(), 2u);
  EXPECT_GT(targets.items[0].Find("tre_rms_mm")->number, 0.0);
  EXPECT_GT(targets.items[0].Find("tre_rms_anisotropic_mm")->number, 0.0);
  EXPECT_EQ(targets.items[0].Find("label")->string, "T-1");
  // The text report prints the same figures.
  const CommandResult text = Register(flags);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  char fre[64];
  std::snprintf(fre, sizeof(fre), "FRE      RMS %.4f mm over 8 pairs",
                report.Find("fre_rms_mm")->number);
  EXPECT_THAT(text.out, HasSubstr(fre));
  char f1[64];
  std::snprintf(f1, sizeof(f1), "  F-1      %9.4f  %9.4f",
                report.Find("residuals_mm")->items[0].number,
                report.Find("leave_one_out_mm")->items[0].number);
  EXPECT_THAT(text.out, HasSubstr(f1));
  EXPECT_THAT(text.out, HasSubstr("Danilchenko-Fitzpatrick 2011"));
}

TEST(RegisterApp, ExcludesTheSlippedLandmark) {
  TempDir dir;
  const std::string out = dir.path() + "/synth";
  ASSERT_EQ(RunCommand(std::string(CISCAL_SYNTH_LANDMARKS_APP) +
                       " --out_dir='" + out +
                       "' --seed=13 --landmarks=10 --slip_landmark=6 "
                       "--slip_mm=10")
                .exit_code,
            0);
  const CommandResult run =
      Register("--moving='" + out + "/tracker.csv' --fixed='" + out +
               "/model.mrk.json' --exclude_outliers --format=json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const JsonValue report = ParseReport(dir, run.out);
  ASSERT_EQ(report.Find("excluded")->items.size(), 1u);
  EXPECT_EQ(report.Find("excluded")->items[0].string, "F-6");
  EXPECT_EQ(report.Find("residuals_mm")->items.size(), 9u);
}

TEST(RegisterApp, OutputFormats) {
  TempDir dir;
  const NoiseFreeFiles files(dir);
  const std::string matrix = dir.path() + "/t.txt";
  const CommandResult run =
      Register(files.Flags() + " --output='" + matrix + "'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.err, HasSubstr("transform written to"));
  std::istringstream text(ReadFileToString(matrix));
  Eigen::Matrix4d m;
  for (int k = 0; k < 16; ++k) text >> m(k / 4, k % 4);
  EXPECT_LT((m - files.problem.moving_to_fixed.matrix()).cwiseAbs().maxCoeff(),
            1e-9);
  const std::string tfm = dir.path() + "/t.tfm";
  ASSERT_EQ(Register(files.Flags() + " --output='" + tfm + "'").exit_code, 0);
  EXPECT_THAT(ReadFileToString(tfm),
              HasSubstr("Transform: AffineTransform_double_3_3"));
  const std::string json = dir.path() + "/t.json";
  ASSERT_EQ(Register(files.Flags() + " --output='" + json + "'").exit_code, 0);
  EXPECT_LT(
      (JsonMatrix4(ReadJsonFile(json)) - files.problem.moving_to_fixed.matrix())
          .cwiseAbs()
          .maxCoeff(),
      1e-9);
}

// Exit 1, one line "error: ...", nothing on stdout, no output file.
void ExpectRefusal(const CommandResult& run, const std::string& says,
                   const std::string& output = "") {
  EXPECT_EQ(run.exit_code, 1) << run.output();
  EXPECT_EQ(run.out, "");
  EXPECT_THAT(run.err, StartsWith("error: "));
  EXPECT_THAT(run.err, HasSubstr(says));
  EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << run.err;
  if (!output.empty()) EXPECT_FALSE(PathExists(output)) << output;
}

TEST(RegisterApp, RefusesWithOneLineAndNoOutput) {
  TempDir dir;
  const NoiseFreeFiles files(dir);
  const std::string out = dir.path() + "/out.txt";
  const std::string output = " --output='" + out + "'";
  ExpectRefusal(Register("--moving='" + files.moving + "'"),
                "give --moving=FILE and --fixed=FILE");
  const std::string line =
      dir.Write("line.csv", "0,0,0\n1,2,3\n2,4,6\n3,6,9\n");
  ExpectRefusal(
      Register("--moving='" + line + "' --fixed='" + line + "'" + output),
      "collinear", out);
  const std::string two = dir.Write("two.csv", "0,0,0\n1,2,3\n");
  ExpectRefusal(
      Register("--moving='" + two + "' --fixed='" + two + "'" + output),
      "registration needs at least 3 points, got 2", out);
  const std::string bad = dir.Write("bad.csv", "1,2,3\n4,5\n");
  ExpectRefusal(
      Register("--moving='" + bad + "' --fixed='" + files.fixed + "'" + output),
      bad + ":2: expected 3 numbers", out);
  const std::string seven = dir.Write(
      "seven.csv", "1,2,3\n4,5,7\n1,9,3\n4,1,2\n0,0,1\n5,5,5\n7,1,3\n");
  ExpectRefusal(Register("--moving='" + seven + "' --fixed='" + files.fixed +
                         "'" + output),
                "the moving list has 7 points and the fixed 8", out);
  ExpectRefusal(Register(files.Flags() + " --registration=icp" + output),
                "unknown registration method \"icp\"", out);
  ExpectRefusal(Register(files.Flags() + " --loss=huber" + output),
                "--loss goes with --refine", out);
  ExpectRefusal(Register(files.Flags() + " --output=x.unknown"),
                "cannot tell the output format");
  const std::string before = ReadFileToString(files.moving);
  ExpectRefusal(Register(files.Flags() + " --output_format=matrix --output='" +
                         files.moving + "'"),
                "is an input of this run");
  EXPECT_EQ(ReadFileToString(files.moving), before);
  const std::string cov = dir.Write("cov.csv", "0.5\n0.5\n");
  ExpectRefusal(
      Register(files.Flags() + " --covariances='" + cov + "'" + output),
      "2 covariances for 8 pairs", out);
}

}  // namespace
}  // namespace ciscal
