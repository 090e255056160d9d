// pivot_app --pivots as a user runs it: a generated digitizing session
// (synth_poses_app --posts), its posts in JSON, register_app reading them,
// and the refusals (exit 1, one line, no output file).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <string>

#include "ciscal/core/pa1_io.h"
#include "ciscal/core/point_list_io.h"
#include "ciscal/core/pose_io.h"
#include "tests/ndi_fixture.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

const std::string kSynth = CISCAL_SYNTH_POSES_APP;
const std::string kPivot = CISCAL_PIVOT_APP;
const std::string kRegister = CISCAL_REGISTER_APP;

// A 4-post session with a revisit and 10% slipped frames at 30 Hz.
std::string Generate(const TempDir& dir) {
  const CommandResult made =
      RunCommand(kSynth + " --out_dir=" + dir.path() +
                 " --posts=4 --revisit --slipped_fraction=0.1 --rate_hz=30 "
                 "--noise=0.15 --seed=5");
  EXPECT_EQ(made.exit_code, 0) << made.output();
  return dir.path() + "/pivot.csv";
}

TEST(MultiPivotApp, DigitizesThePostsAndRegisterAppReadsThem) {
  TempDir dir;
  const std::string poses = Generate(dir);
  const std::string json = dir.path() + "/posts.json";
  const CommandResult run = RunCommand(
      kPivot + " --poses=" + poses +
      " --pivots=4 --frame_rate_hz=30 --format=json --output=" + json);
  ASSERT_EQ(run.exit_code, 0) << run.output();
  EXPECT_NE(run.out.find("\"episodes\": ["), std::string::npos);
  EXPECT_NE(run.out.find("\"unused_frames\""), std::string::npos);
  // The posts in order of first visit, against the truth's.
  const PointList posts = ReadPointList(json);
  const PointList truth = ReadPointList(dir.path() + "/pivot-truth.json");
  ASSERT_EQ(posts.points.size(), 4);
  ASSERT_EQ(truth.points.size(), 4);
  for (int p = 0; p < 4; ++p) {
    EXPECT_LT((posts.points.point(p) - truth.points.point(p)).norm(), 0.5);
  }
  const CommandResult registered = RunCommand(
      kRegister + " --moving=" + json + " --fixed=" + dir.path() +
      "/pivot-model.csv --targets=" + dir.path() + "/pivot-targets.csv");
  ASSERT_EQ(registered.exit_code, 0) << registered.output();
  EXPECT_NE(registered.out.find("pairs    4 by order"), std::string::npos)
      << registered.out;

  // A known tip: the text says so.
  const CommandResult known = RunCommand(kPivot + " --poses=" + poses +
                                         " --tip=0,0,-150 --frame_rate_hz=30");
  ASSERT_EQ(known.exit_code, 0) << known.output();
  EXPECT_NE(known.out.find("(tool frame, given)"), std::string::npos);
}

TEST(MultiPivotApp, Refusals) {
  TempDir dir;
  const std::string poses = Generate(dir);
  const std::string out = dir.path() + "/never.json";
  const auto refused = [&](const std::string& flags, const std::string& what) {
    const CommandResult run = RunCommand(kPivot + " --poses=" + poses + " " +
                                         flags + " --output=" + out);
    EXPECT_EQ(run.exit_code, 1) << flags << ": " << run.output();
    EXPECT_NE(run.err.find(what), std::string::npos) << run.err;
    EXPECT_FALSE(PathExists(out)) << flags;
  };
  refused("--pivots=3 --frame_rate_hz=30",
          "error: found 4 posts in 5 pivot episodes, but 3 were required");
  refused("--pivots=zero", "--pivots must be auto or a number of posts");
  refused("--pivots=0", "--pivots must be auto or a number of posts");
  refused("--tip=1,2", "--tip must be x,y,z in mm");
  refused("--pivots=auto --method=horn", "--pivots runs the robust pose model");
  // A one-pivot recording of 20 frames holds no window of 1 s at 20 Hz.
  const CommandResult single =
      RunCommand(kPivot + " --poses=" + std::string(CISCAL_POSE_DATA_DIR) +
                 "/pivot.csv --pivots=auto");
  EXPECT_EQ(single.exit_code, 1) << single.output();
  EXPECT_NE(single.err.find("error: no pivot found"), std::string::npos)
      << single.err;
}

// The marker model: the same session's markers as a
// PA1 empivot file; pivot_app picks the marker model for a marker
// recording and reports the posts in the same JSON shape.
TEST(MultiPivotApp, MarkerModelOnTheMarkers) {
  TempDir dir;
  Generate(dir);
  const std::string markers = dir.path() + "/pivot-empivot.txt";
  const std::string json = dir.path() + "/posts.json";
  const CommandResult run = RunCommand(
      kPivot + " --empivot=" + markers +
      " --pivots=4 --frame_rate_hz=30 --format=json --output=" + json);
  ASSERT_EQ(run.exit_code, 0) << run.output();
  EXPECT_NE(run.out.find("\"method\": \"multi_pivot_markers\""),
            std::string::npos);
  EXPECT_NE(run.out.find("\"post_sigma_mm\""), std::string::npos);
  EXPECT_NE(run.out.find("\"episodes\": ["), std::string::npos);
  EXPECT_NE(run.out.find("\"unused_frames\""), std::string::npos);
  const PointList posts = ReadPointList(json);
  const PointList truth = ReadPointList(dir.path() + "/pivot-truth.json");
  ASSERT_EQ(posts.points.size(), 4);
  for (int p = 0; p < 4; ++p) {
    EXPECT_LT((posts.points.point(p) - truth.points.point(p)).norm(), 0.5);
  }
  const CommandResult text = RunCommand(kPivot + " --empivot=" + markers +
                                        " --pivots=auto --frame_rate_hz=30");
  ASSERT_EQ(text.exit_code, 0) << text.output();
  EXPECT_NE(text.out.find("robust joint marker model"), std::string::npos);
  // --model=pose on the poses registered from the same markers.
  const CommandResult pose =
      RunCommand(kPivot + " --empivot=" + markers +
                 " --pivots=auto --model=pose --frame_rate_hz=30");
  ASSERT_EQ(pose.exit_code, 0) << pose.output();
  EXPECT_NE(pose.out.find("robust pose model"), std::string::npos);

  const auto refused = [&](const std::string& flags, const std::string& what) {
    const CommandResult bad = RunCommand(kPivot + " " + flags);
    EXPECT_EQ(bad.exit_code, 1) << flags << ": " << bad.output();
    EXPECT_NE(bad.err.find(what), std::string::npos) << bad.err;
  };
  refused("--poses=" + dir.path() + "/pivot.csv --pivots=auto --model=markers",
          "--model=markers needs the markers");
  refused("--empivot=" + markers + " --tip=0,0,-150 --model=markers",
          "a known tip goes with the pose model");
  refused("--empivot=" + markers + " --pivots=auto --model=joint",
          "unknown --model \"joint\"; valid: pose, markers");
}

// The same session as NDI ToolTracker exports it (its markers in every row,
// the frames the tracker lost as "Missing" rows): --model=markers takes the
// markers from the CSV and finds the same posts.
TEST(MultiPivotApp, MarkerModelOnAnNdiExport) {
  TempDir dir;
  const PoseRecording poses = ReadPoseRecording(Generate(dir));
  const EmPivot markers = ReadEmPivot(dir.path() + "/pivot-empivot.txt");
  const int width = 1 + 13 + 4 * 4;
  std::string csv = NdiHeaderRow(1, width);
  size_t next_pose = 0;
  for (size_t frame = 0; frame < markers.frames.size(); ++frame) {
    const bool tracked = next_pose < poses.frame_ids.size() &&
                         poses.frame_ids[next_pose] == std::to_string(frame);
    if (!tracked) {
      csv += NdiPadded("1," + NdiToolFields(kNdiTool1, frame, false), width);
      continue;
    }
    const Rigid3& pose = poses.poses[next_pose++];
    const Eigen::Quaterniond q(pose.linear());
    const PointCloud& seen = markers.frames[frame];
    char buffer[160];
    std::snprintf(buffer, sizeof(buffer),
                  "1,%s,%zu,1,OK,%.9f,%.9f,%.9f,%.9f,%.4f,%.4f,%.4f,0.1,%d",
                  kNdiTool1, frame, q.w(), q.x(), q.y(), q.z(),
                  pose.translation().x(), pose.translation().y(),
                  pose.translation().z(), seen.size());
    std::string row = buffer;
    for (int m = 0; m < seen.size(); ++m) {
      std::snprintf(buffer, sizeof(buffer), ",OK,%.4f,%.4f,%.4f",
                    seen.point(m).x(), seen.point(m).y(), seen.point(m).z());
      row += buffer;
    }
    csv += NdiPadded(row, width);
  }
  ASSERT_EQ(next_pose, poses.poses.size());
  const std::string ndi = dir.Write("ndi.csv", csv);
  const std::string json = dir.path() + "/posts.json";
  const CommandResult run =
      RunCommand(kPivot + " --poses=" + ndi +
                 " --pivots=4 --model=markers --frame_rate_hz=30 "
                 "--format=json --output=" +
                 json);
  ASSERT_EQ(run.exit_code, 0) << run.output();
  EXPECT_NE(run.out.find("\"method\": \"multi_pivot_markers\""),
            std::string::npos);
  const PointList posts = ReadPointList(json);
  const PointList truth = ReadPointList(dir.path() + "/pivot-truth.json");
  ASSERT_EQ(posts.points.size(), 4);
  for (int p = 0; p < 4; ++p) {
    EXPECT_LT((posts.points.point(p) - truth.points.point(p)).norm(), 0.5);
  }
}

}  // namespace
}  // namespace ciscal
