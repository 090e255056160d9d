#include "core/ndi_tooltracker_csv.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/pose_io.h"
#include "solvers/pivot_algebraic.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

// Tool names as NDI ToolTracker writes them, and its value for "lost".
constexpr char kTool1[] = "Port 1: NDI 8700449  s/n:34800017";
constexpr char kTool2[] = "Port 2: NDI 8700338  s/n:34800042";
constexpr char kLost[] = "-3.697314E+028";

using testing::HasSubstr;
using testing::ThrowsMessage;

std::string HeaderRow(int num_tools, int width) {
  std::string row = "Tools";
  int fields = 1;
  for (int t = 0; t < num_tools; ++t) {
    row += std::string(",") + (t == 0 ? kTool1 : kTool2) +
           ",Frame,Face,State,Q0,Qx,Qy,Qz,Tx,Ty,Tz,Error,Markers";
    for (int k = 0; k < 4; ++k) row += ",State,Tx,Ty,Tz";
    fields += 29;
  }
  for (; fields < width; ++fields) row += ",";
  return row + "\n";
}

// One tool's fields of a row: a tracked pose (rotation about z by `deg`,
// translation t) with its 4 markers, or a lost tool.
std::string ToolFields(const char* tool, int frame, bool ok, double deg = 0,
                       const Vec3& t = Vec3(100, 200, -1500)) {
  char buffer[256];
  if (!ok) {
    std::string fields =
        std::string(tool) + "," + std::to_string(frame) + ",1,Too Few Markers";
    for (int k = 0; k < 7; ++k) fields += std::string(",") + kLost;
    fields += ",0,20";
    for (int k = 0; k < 20; ++k) {
      fields += std::string(k % 3 == 0 ? ",OK" : ",Missing") + "," + kLost +
                "," + kLost + "," + kLost;
    }
    return fields;
  }
  const double half = deg * M_PI / 360;
  std::snprintf(buffer, sizeof(buffer),
                "%s,%d,1,OK,%.7f,0,0,%.7f,%.3f,%.3f,%.3f,0.1,4", tool, frame,
                std::cos(half), std::sin(half), t.x(), t.y(), t.z());
  std::string fields = buffer;
  const Rigid3 pose =
      MakeRigid(Eigen::AngleAxisd(deg * M_PI / 180, Vec3::UnitZ()).matrix(), t);
  for (const Vec3& m :
       {Vec3(0, 0, 0), Vec3(50, 0, 0), Vec3(0, 30, 0), Vec3(10, 10, 40)}) {
    const Vec3 p = pose * m;
    std::snprintf(buffer, sizeof(buffer), ",OK,%.3f,%.3f,%.3f", p.x(), p.y(),
                  p.z());
    fields += buffer;
  }
  return fields;
}

// Pads a row to `width` fields.
std::string Padded(const std::string& row, int width) {
  int fields = 1;
  for (char c : row) fields += c == ',';
  return row + std::string(std::max(0, width - fields), ',') + "\n";
}

// Two tools; tool 2 lost in frames 11 and 13.
std::string TwoToolFile() {
  const int width = 200;
  std::string text = HeaderRow(2, width);
  for (int frame = 10; frame < 15; ++frame) {
    const bool lost = frame == 11 || frame == 13;
    text += Padded("2," + ToolFields(kTool1, frame, true, 5) + "," +
                       ToolFields(kTool2, frame, !lost, 10.0 * frame),
                   width);
  }
  return text;
}

TEST(NdiToolTracker, ReadsTheChosenToolCountsLostRowsAndKeepsMarkers) {
  TempDir dir;
  const std::string path = dir.Write("tt.csv", TwoToolFile());
  PoseReadOptions options;
  options.tool = "34800042";  // the serial number of tool 2
  const PoseRecording rec = ReadPoseRecording(path, options);
  EXPECT_EQ(rec.format, PoseFormat::kCsv);
  EXPECT_EQ(rec.tool_name, kTool2);
  EXPECT_EQ(rec.frame_ids, (std::vector<std::string>{"10", "12", "14"}));
  EXPECT_EQ(rec.frame_indices, (std::vector<int>{0, 2, 4}));
  EXPECT_EQ(DescribeSkipped(rec),
            "2 of 5 frames skipped: 2 State Too Few Markers");
  EXPECT_EQ(rec.skipped.at(1).frame_id, "13");
  EXPECT_EQ(rec.tracking_error_mm, (std::vector<double>{0.1, 0.1, 0.1}));
  ASSERT_EQ(rec.poses.size(), 3u);
  ASSERT_EQ(rec.markers.size(), 3u);
  for (size_t k = 0; k < rec.poses.size(); ++k) {
    // A marker is R(q) m + T: marker 2 is m = (50, 0, 0).
    EXPECT_LT((rec.markers[k].point(1) - rec.poses[k] * Vec3(50, 0, 0)).norm(),
              2e-3);
  }
  const double angle = Eigen::AngleAxisd(rec.poses[1].linear()).angle();
  EXPECT_NEAR(angle, 120 * M_PI / 180, 1e-6);
  options.tool = "port 1";  // case-insensitive
  EXPECT_EQ(ReadPoseRecording(path, options).poses.size(), 5u);
}

TEST(NdiToolTracker, SeveralToolsWithoutAChoiceAreRefusedListingThem) {
  TempDir dir;
  const std::string path = dir.Write("tt.csv", TwoToolFile());
  EXPECT_THAT([&] { ReadPoseRecording(path); },
              ThrowsMessage<InputError>(
                  HasSubstr(path + ":1: the file holds 2 tools (\"" + kTool1 +
                            "\", \"" + kTool2 + "\"); choose one")));
  PoseReadOptions options;
  options.tool = "NDI";
  EXPECT_THAT([&] { ReadPoseRecording(path, options); },
              ThrowsMessage<InputError>(
                  HasSubstr(path + ":1: \"NDI\" matches 2 tools")));
  options.tool = "Port 3";
  EXPECT_THAT([&] { ReadPoseRecording(path, options); },
              ThrowsMessage<InputError>(HasSubstr(
                  path + ":1: no tool matches \"Port 3\"; the file holds")));
}

TEST(NdiToolTracker, AMissingMarkerInATrackedRowLeavesTheMarkersOut) {
  const int width = 60;
  std::string text = HeaderRow(1, width);
  text += Padded("1," + ToolFields(kTool1, 1, true, 0), width);
  std::string row = ToolFields(kTool1, 2, true, 30);
  // Marker 3 not seen although the tool is.
  const size_t at = row.find(",OK,", row.find(",OK,", row.find(",4,") + 3) + 1);
  row.replace(row.find(",OK,", at + 1), 4, ",Missing,");
  text += Padded("1," + row, width);
  TempDir dir;
  const PoseRecording rec = ReadPoseRecording(dir.Write("tt.csv", text));
  EXPECT_EQ(rec.poses.size(), 2u);
  EXPECT_TRUE(rec.markers.empty());
  ASSERT_EQ(rec.notes.size(), 1u);
  EXPECT_THAT(rec.notes[0],
              HasSubstr("marker positions not used (frame 2 has marker 4 in "
                        "State Missing)"));
}

// The shared sample (../shared/data/formats, data/README.md): NDI's layout,
// two tools, lost rows, a slipped segment and the truth beside it.
TEST(NdiToolTracker, SharedSampleGivesTheStylusAndItsTruth) {
  const std::string pa1 = CourseDataDir();
  const std::string path = pa1 + "/../formats/ndi-tooltracker-two-tools.csv";
  if (pa1.empty() || !PathExists(path)) GTEST_SKIP() << "no " << path;
  EXPECT_THAT([&] { ReadPoseRecording(path); },
              ThrowsMessage<InputError>(HasSubstr("the file holds 2 tools")));
  std::ifstream truth_file(path + ".truth");
  std::string line, tool;
  Vec3 tip, post;
  while (std::getline(truth_file, line)) {
    std::istringstream fields(line);
    std::string key;
    fields >> key;
    if (key == "stylus") std::getline(fields >> std::ws, tool);
    if (key == "tip") fields >> tip.x() >> tip.y() >> tip.z();
    if (key == "post") fields >> post.x() >> post.y() >> post.z();
  }
  PoseReadOptions options;
  options.tool = "Port 2";
  const PoseRecording rec = ReadPoseRecording(path, options);
  EXPECT_EQ(rec.tool_name, tool);
  EXPECT_EQ(rec.poses.size(), 395u);
  EXPECT_EQ(DescribeSkipped(rec),
            "5 of 400 frames skipped: 5 State Too Few Markers");
  EXPECT_EQ(rec.frame_ids.at(0), "5000");
  EXPECT_EQ(rec.markers.size(), 395u);
  // The slipped segment pulls least squares off; within a few mm still.
  const PivotResult fit = SolvePivotAlgebraic(rec.poses);
  EXPECT_LT((fit.post - post).norm(), 5.0);
  EXPECT_LT((fit.tip - tip).norm(), 5.0);
}

struct BadNdiCase {
  const char* name;
  std::string text;
  int line;
  const char* message;
};

std::vector<BadNdiCase> BadNdiCases() {
  const int width = 60;
  const std::string head = HeaderRow(1, width);
  const std::string good = Padded("1," + ToolFields(kTool1, 1, true, 0), width);
  std::string short_row = "1," + ToolFields(kTool1, 2, true, 20);
  short_row = short_row.substr(0, short_row.rfind(",OK,"));
  std::string not_a_number = "1," + ToolFields(kTool1, 2, true, 20);
  not_a_number.replace(not_a_number.find(",0,0,"), 5, ",0,abc,");
  std::string lost_in_ok = "1," + ToolFields(kTool1, 2, true, 20);
  lost_in_ok.replace(lost_in_ok.find(",0.1,4"), 4, std::string(",") + kLost);
  std::string bad_count = Padded("1," + ToolFields(kTool1, 1, false), width);
  bad_count.replace(bad_count.find(",0,20,"), 6, ",0,999,");
  return {
      {"ShortRow", head + good + short_row + "\n", 3,
       "tool \"Port 1: NDI 8700449  s/n:34800017\" announces 4 markers, which "
       "need columns 15 to 30, but the row has 26 (truncated row?)"},
      {"UnknownTool",
       head + good + Padded("1," + ToolFields(kTool2, 2, true, 0), width), 3,
       "column 2: unknown tool \"Port 2: NDI 8700338  s/n:34800042\"; the "
       "header names \"Port 1"},
      {"NotANumber", head + good + not_a_number + "\n", 3,
       "expected a number in column 8 (Qy of tool"},
      {"LostValueInATrackedRow", head + good + lost_in_ok + "\n", 3,
       "column 13 (Error of tool \"Port 1: NDI 8700449  s/n:34800017\"): "
       "NDI's lost-tool value"},
      {"AllRowsLost",
       head + Padded("1," + ToolFields(kTool1, 1, false), width) +
           Padded("1," + ToolFields(kTool1, 2, false), width),
       3,
       "no row has tool \"Port 1: NDI 8700449  s/n:34800017\" in State OK (2 "
       "Too Few Markers); expected at least one tracked frame"},
      {"BadToolCount", head + "x" + good.substr(1), 2,
       "expected the number of tools (a whole number from 1 to 1) in column 1"},
      {"BadMarkerCount", head + bad_count, 2,
       "expected Markers (a whole number from 0 to 100) in column 14, found "
       "\"999\""},
      {"BadHeader", "Tools,Port 1,Frame,Face,Status\n" + good, 1,
       "header column 5: expected \"State\""},
      {"JunkPadding", head + good.substr(0, good.size() - 2) + "x\n", 2,
       "column 59: expected empty padding after the row's 1 tools, found "
       "\"x\""},
      {"NoRows", head, 1, "expected data rows after the header row"},
  };
}

TEST(NdiToolTracker, MalformedFilesFailWithFileLineAndWhatWasExpected) {
  TempDir dir;
  for (const BadNdiCase& c : BadNdiCases()) {
    SCOPED_TRACE(c.name);
    const std::string path = dir.Write(std::string(c.name) + ".csv", c.text);
    EXPECT_THAT([&] { ReadPoseRecording(path); },
                ThrowsMessage<InputError>(HasSubstr(
                    path + ":" + std::to_string(c.line) + ": " + c.message)));
  }
}

}  // namespace
}  // namespace ciscal
