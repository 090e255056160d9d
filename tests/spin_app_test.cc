// pivot_app --spin as a user runs it: the full tool-tip
// frame in every output format, and the refusals.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "ciscal/core/pose_io.h"
#include "ciscal/sim/random.h"
#include "ciscal/sim/synthetic_spin.h"
#include "ciscal/solvers/spin/spin_types.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

CommandResult PivotApp(const std::string& args) {
  return RunCommand(std::string(CISCAL_PIVOT_APP) + " " + args);
}

// A pivot and a spin recording of one tool (synth_poses_app's: tip 0 0
// -150, shaft axis along SpinScenario's default).
void Generate(const TempDir& dir) {
  const CommandResult made = RunCommand(
      std::string(CISCAL_SYNTH_POSES_APP) + " --out_dir=" + dir.path() +
      " --seed=5 --frames=200 --spin_frames=200");
  ASSERT_EQ(made.exit_code, 0) << made.output();
  ASSERT_THAT(made.out, HasSubstr("true shaft axis"));
}

TEST(SpinAppTest, MatrixOutputHoldsTheToolTipFrame) {
  TempDir dir;
  Generate(dir);
  const std::string out = dir.path() + "/tip.txt";
  const CommandResult run = PivotApp(
      "--poses=" + dir.path() + "/pivot-matrices.txt --spin=" + dir.path() +
      "/spin-matrices.txt --output=" + out + " --format=json");
  ASSERT_EQ(run.exit_code, 0) << run.output();
  EXPECT_THAT(run.out, HasSubstr("\"spin\": {"));
  EXPECT_THAT(run.out, HasSubstr("\"axis_radius_95_deg\""));
  std::istringstream text(ReadFileToString(out));
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i) text >> m(i / 4, i % 4);
  ASSERT_TRUE(text) << ReadFileToString(out);
  EXPECT_THAT(ReadFileToString(out), HasSubstr("rotation: calibrated"));
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  const Vec3 tip = m.block<3, 1>(0, 3);
  EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  EXPECT_LT((tip - Vec3(0, 0, -150)).norm(), 1.0);
  // -Z from the tip toward the markers, along the true shaft within the
  // report's 95% radius (a loose bound: one recording).
  const Vec3 truth = SpinScenario().shaft_axis.normalized();
  const Vec3 minus_z = -r.col(2);
  EXPECT_GT(minus_z.dot(truth), 0.0);
  EXPECT_LT(AxisAngleDeg(minus_z, truth), 1.0);
  EXPECT_GT(r(0, 0), 0.9);  // X: the tool's X across the shaft
}

TEST(SpinAppTest, PlusXmlAndTextReport) {
  TempDir dir;
  Generate(dir);
  const std::string out = dir.path() + "/tip.xml";
  const CommandResult run =
      PivotApp("--poses=" + dir.path() + "/pivot.igs.mha --spin=" + dir.path() +
               "/spin.igs.mha --output=" + out);
  ASSERT_EQ(run.exit_code, 0) << run.output();
  EXPECT_THAT(run.out, HasSubstr("Spin calibration (shaft axis)"));
  EXPECT_THAT(run.out, HasSubstr("95% radius"));
  EXPECT_THAT(run.out, HasSubstr("PLUS's closed form"));
  EXPECT_THAT(ReadFileToString(out), HasSubstr("From=\"StylusTip\""));
  EXPECT_THAT(ReadFileToString(out), HasSubstr("rotation: calibrated"));
}

TEST(SpinAppTest, RefusesWithoutWriting) {
  TempDir dir;
  Generate(dir);
  // A spin recording that barely turns.
  SpinScenario little;
  little.spin_range_deg = 10.0;
  little.spin_sweeps = 1.0;
  little.tip_mm = Vec3(0, 0, -150);
  Rng rng(1);
  const std::string small =
      dir.Write("small.txt", PoseMatricesText(MakePoseRecording(
                                 GenerateSpinRecording(little, &rng).poses)));
  const std::string out = dir.path() + "/tip.xml";
  const std::string pivot = "--poses=" + dir.path() + "/pivot-matrices.txt";
  struct Case {
    std::string args, message;
  } cases[] = {
      {pivot + " --spin=" + small, "turned only"},
      {pivot + " --spin=" + dir.path() + "/pivot-matrices.txt",
       "is this a pivot recording?"},
      {pivot + " --spin=" + small + " --min_spin_deg=400", "min_spin_deg"},
  };
  for (const Case& c : cases) {
    const CommandResult run = PivotApp(c.args + " --output=" + out);
    EXPECT_EQ(run.exit_code, 1) << c.args << "\n" << run.output();
    EXPECT_THAT(run.err, HasSubstr("error: ")) << c.args;
    EXPECT_THAT(run.err, HasSubstr(c.message)) << c.args;
    EXPECT_FALSE(PathExists(out)) << c.args;
  }
}

TEST(SpinAppTest, SpinNeedsAPoseRecording) {
  TempDir dir;
  Generate(dir);
  const std::string empivot =
      std::string(CISCAL_SOURCE_DIR) + "/data/synth-a-empivot.txt";
  const CommandResult run = PivotApp(
      "--empivot=" + empivot + " --spin=" + dir.path() + "/spin-matrices.txt");
  EXPECT_EQ(run.exit_code, 1) << run.output();
  EXPECT_THAT(run.err, HasSubstr("--spin needs the pivot from --poses"));
  EXPECT_THAT(run.out, Not(HasSubstr("Spin calibration")));
}

}  // namespace
}  // namespace ciscal
