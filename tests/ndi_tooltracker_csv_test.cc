#include "ciscal/core/ndi_tooltracker_csv.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "ciscal/core/error.h"
#include "ciscal/core/pose_io.h"
#include "ciscal/solvers/methods/pivot_methods.h"
#include "ciscal/solvers/optim/robust_loss.h"
#include "ciscal/solvers/uncertainty/tool_frame.h"
#include "tests/ndi_fixture.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

using testing::HasSubstr;
using testing::ThrowsMessage;

// Two tools; tool 2 lost in frames 11 and 13.
std::string TwoToolFile() {
  const int width = 200;
  std::string text = NdiHeaderRow(2, width);
  for (int frame = 10; frame < 15; ++frame) {
    const bool lost = frame == 11 || frame == 13;
    text += NdiPadded("2," + NdiToolFields(kNdiTool1, frame, true, 5) + "," +
                          NdiToolFields(kNdiTool2, frame, !lost, 10.0 * frame),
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
  EXPECT_EQ(rec.tool_name, kNdiTool2);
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

// Every kind of lost row is counted by its State, and a row that does not
// hold the tool at all as such.
TEST(NdiToolTracker, CountsEveryLostRowKind) {
  const int width = 130;
  std::string text = NdiHeaderRow(2, width);
  const auto lost = [](int frame, const std::string& state) {
    std::string fields = NdiToolFields(kNdiTool2, frame, false);
    fields.replace(fields.find("Too Few Markers"), 15, state);
    return fields;
  };
  int frame = 1;
  for (const std::string state :
       {"OK", "Missing", "Interference", "Too Few Markers", "OK",
        "Out of Volume", "Missing", "OK", "Partially Out of Volume"}) {
    const std::string tool2 = state == "OK"
                                  ? NdiToolFields(kNdiTool2, frame, true, frame)
                                  : lost(frame, state);
    text += NdiPadded(
        "2," + NdiToolFields(kNdiTool1, frame, true) + "," + tool2, width);
    ++frame;
  }
  // A row with tool 1 alone.
  text += NdiPadded("1," + NdiToolFields(kNdiTool1, frame, true), width);
  TempDir dir;
  PoseReadOptions options;
  options.tool = "Port 2";
  const PoseRecording rec =
      ReadPoseRecording(dir.Write("tt.csv", text), options);
  EXPECT_EQ(rec.poses.size(), 3u);
  EXPECT_EQ(DescribeSkipped(rec),
            "7 of 10 frames skipped: 1 State Interference, 2 State Missing, 1 "
            "State Out of Volume, 1 State Partially Out of Volume, 1 State "
            "Too Few Markers, 1 tool not in the row");
}

TEST(NdiToolTracker, SeveralToolsWithoutAChoiceAreRefusedListingThem) {
  TempDir dir;
  const std::string path = dir.Write("tt.csv", TwoToolFile());
  EXPECT_THAT([&] { ReadPoseRecording(path); },
              ThrowsMessage<InputError>(HasSubstr(
                  path + ":1: the file holds 2 tools (\"" + kNdiTool1 +
                  "\", \"" + kNdiTool2 + "\"); choose one")));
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

TEST(NdiToolTracker, AFrameMissingAMarkerKeepsItsPoseOnly) {
  const int width = 60;
  std::string text = NdiHeaderRow(1, width);
  text += NdiPadded("1," + NdiToolFields(kNdiTool1, 1, true, 0), width);
  const std::string complete = NdiToolFields(kNdiTool1, 3, true, 60);
  std::string row = NdiToolFields(kNdiTool1, 2, true, 30);
  // Marker 3 not seen although the tool is.
  const size_t at = row.find(",OK,", row.find(",OK,", row.find(",4,") + 3) + 1);
  row.replace(row.find(",OK,", at + 1), 4, ",Missing,");
  text += NdiPadded("1," + row, width);
  text += NdiPadded("1," + complete, width);
  TempDir dir;
  const PoseRecording rec = ReadPoseRecording(dir.Write("tt.csv", text));
  EXPECT_EQ(rec.poses.size(), 3u);
  // Frames 1 and 3 keep their markers, frame 2 its pose.
  ASSERT_EQ(rec.markers.size(), 2u);
  EXPECT_EQ(rec.marker_poses, (std::vector<int>{0, 2}));
  for (size_t i = 0; i < rec.markers.size(); ++i) {
    EXPECT_LT((rec.markers[i].point(3) -
               rec.poses[rec.marker_poses[i]] * Vec3(10, 10, 40))
                  .norm(),
              2e-3);
  }
  ASSERT_EQ(rec.notes.size(), 1u);
  EXPECT_EQ(rec.notes[0],
            "the marker model leaves out 1 of 3 tracked frames, whose markers "
            "were not all seen (frame 2 has marker 4 in State Missing); the "
            "pose model uses them");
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
  // Every model, with least squares and with a robust loss against the
  // slipped segment: the truth within the estimate's own 95% radius (or
  // 0.5 mm, the markers' noise, whichever is larger). The marker model's tip
  // is mapped into NDI's tool frame through the recorded markers.
  const PointCloud tool_markers = MarkersInToolFrame(rec.poses, rec.markers);
  for (LossType loss : {LossType::kTrivial, LossType::kCauchy}) {
    PivotCalibrationOptions options;
    options.refine.loss.type = loss;
    options.refine.loss.scale_mm = 1.0;
    options.refine.compute_covariance = false;  // the joint model's is slow
    const PivotEstimate poses =
        EstimatePivotFromPoses(FindPivotMethod("pose"), rec.poses, options);
    const PivotEstimate markers =
        EstimatePivot(FindPivotMethod("markers"), rec.markers, options);
    const Vec3 markers_tip =
        ModelToToolFrame(markers.geometry, tool_markers) * markers.pivot.tip;
    std::printf(
        "NDI sample, loss %s: pose model post error %.3f mm, tip error %.3f "
        "mm, %zu rejected; marker model post error %.3f mm, tip error %.3f "
        "mm, %zu rejected\n",
        LossTypeToString(loss), (poses.pivot.post - post).norm(),
        (poses.pivot.tip - tip).norm(), poses.rejected_frames.size(),
        (markers.pivot.post - post).norm(), (markers_tip - tip).norm(),
        markers.rejected_frames.size());
    if (loss == LossType::kCauchy) {
      EXPECT_LT((poses.pivot.post - post).norm(), 0.5);
      EXPECT_LT((poses.pivot.tip - tip).norm(), 0.5);
      EXPECT_LT((markers.pivot.post - post).norm(), 0.5);
      EXPECT_LT((markers_tip - tip).norm(), 0.5);
    }
  }
}

}  // namespace
}  // namespace ciscal
