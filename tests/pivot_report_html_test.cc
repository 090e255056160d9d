// The HTML report: one self-contained page that marks every rejected and
// static frame, prints tip and post as the text report does, names the
// least-rotated tool axis, and escapes what the recording names.

#include "ciscal/calib/pivot_report_html.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "ciscal/calib/pivot_calibration.h"
#include "ciscal/calib/pivot_recording.h"
#include "ciscal/calib/pivot_report.h"
#include "ciscal/core/string_util.h"
#include "ciscal/sim/random.h"
#include "ciscal/sim/synthetic.h"

namespace ciscal {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos;
       at = text.find(what, at + what.size())) {
    ++n;
  }
  return n;
}

// The id of a frame of SlippedPoseRecording from its number.
int FrameId(int number) { return 5000 + (number - 1000) / 10; }

// A pose recording with slipped frames (the tip 15 mm off the post), the
// tool resting for its last 12 frames, frames numbered from 1000 in steps
// of 10 with ids from 5000 in steps of 1, and a hostile source name.
PivotRecording SlippedPoseRecording() {
  PivotScenario scenario;
  scenario.num_frames = 80;
  scenario.outlier_fraction = 0.1;
  Rng rng = TrialRng(11, 0);
  const SyntheticPivot synthetic = GeneratePivotRecording(scenario, &rng);
  std::normal_distribution<double> noise;
  PivotRecording recording;
  recording.label = "stylus & co";
  recording.source = "<script>alert('x')</script>.txt";
  recording.notes.push_back("a note with <b>markup</b>");
  for (size_t k = 0; k < synthetic.poses.size(); ++k) {
    Rigid3 pose = synthetic.poses[k];
    pose.translation() += 0.1 * Vec3(noise(rng), noise(rng), noise(rng));
    if (std::find(synthetic.outlier_frames.begin(),
                  synthetic.outlier_frames.end(),
                  static_cast<int>(k)) != synthetic.outlier_frames.end()) {
      pose.translation() += Vec3(15, 0, 0);
    }
    recording.poses.push_back(pose);
  }
  // At rest on the post: one true pose, tracked with a tenth of the noise.
  const Rigid3 rest = synthetic.poses.back();
  for (int k = 0; k < 12; ++k) {
    Rigid3 pose = rest;
    pose.translation() += 0.01 * Vec3(noise(rng), noise(rng), noise(rng));
    recording.poses.push_back(pose);
  }
  for (size_t k = 0; k < recording.poses.size(); ++k) {
    recording.frame_numbers.push_back(1000 + 10 * static_cast<int>(k));
    recording.frame_ids.push_back(std::to_string(5000 + k));
  }
  return recording;
}

void ExpectWellFormed(const std::string& html) {
  EXPECT_EQ(Count(html, "<html"), 1);
  EXPECT_EQ(Count(html, "</html>"), 1);
  EXPECT_EQ(Count(html, "<body"), 1);
  EXPECT_EQ(Count(html, "</body>"), 1);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_GE(Count(html, "<svg"), 4);  // residual, coverage, tip, post
  EXPECT_EQ(Count(html, "<svg"), Count(html, "</svg>"));
  EXPECT_EQ(Count(html, "<text"), Count(html, "</text>"));
  EXPECT_EQ(Count(html, "<table"), Count(html, "</table>"));
  // Self-contained: nothing fetched, no script.
  EXPECT_THAT(html, Not(HasSubstr("http://")));
  EXPECT_THAT(html, Not(HasSubstr("https://")));
  EXPECT_THAT(html, Not(HasSubstr("<script")));
  EXPECT_THAT(html, Not(HasSubstr("url(")));
  EXPECT_THAT(html, Not(HasSubstr("@import")));
  EXPECT_THAT(html, Not(::testing::ContainsRegex("[-> \"]nan[< \"]")));
}

TEST(PivotReportHtml, MarksRejectedAndStaticFramesOfAPoseRecording) {
  const PivotRecording recording = SlippedPoseRecording();
  const PivotCalibration calibration = CalibratePivot(recording);
  const PivotEstimate& estimate = calibration.estimate;
  ASSERT_FALSE(estimate.rejected_frames.empty());
  ASSERT_TRUE(calibration.hygiene.has_value());
  ASSERT_FALSE(calibration.hygiene->static_frames.empty());
  const std::string html = PivotReportHtml(recording, calibration);
  ExpectWellFormed(html);

  // Tip and post as the text report prints them (4 decimals).
  const std::string text = PivotReportText(recording, calibration);
  for (const Vec3& point : {estimate.pivot.tip, estimate.pivot.post}) {
    for (int a = 0; a < 3; ++a) {
      const std::string number = StringPrintf("%.4f", point[a]);
      EXPECT_THAT(text, HasSubstr(number));
      EXPECT_THAT(html, HasSubstr(number));
    }
  }
  const PointUncertainty& post = HeadlinePost(estimate);
  ASSERT_TRUE(post.valid);
  EXPECT_THAT(html, HasSubstr(StringPrintf(
                        "%.4f %.4f %.4f", post.semi_axes_95_mm.x(),
                        post.semi_axes_95_mm.y(), post.semi_axes_95_mm.z())));

  // Every frame is plotted, named by its id as the text report names it;
  // every rejected one ringed, every static one a square.
  for (const int number : recording.frame_numbers) {
    EXPECT_THAT(html, HasSubstr("data-frame=\"" +
                                std::to_string(FrameId(number)) + "\""))
        << number;
  }
  std::vector<int> rejected_ids, static_ids;
  for (const int frame : estimate.rejected_frames) {
    EXPECT_GE(frame, 1000);
    rejected_ids.push_back(FrameId(frame));
    EXPECT_THAT(html, HasSubstr("<circle class=\"rejected\" data-frame=\"" +
                                std::to_string(FrameId(frame)) + "\""))
        << frame;
  }
  EXPECT_EQ(Count(html, "class=\"rejected\""),
            static_cast<int>(estimate.rejected_frames.size()));
  EXPECT_THAT(text, HasSubstr(FormatFrameRanges(rejected_ids)));
  EXPECT_THAT(
      html,
      HasSubstr(FormatFrameRanges(rejected_ids)
                    .substr(FormatFrameRanges(rejected_ids).find(": ") + 2)));
  for (const int frame : calibration.hygiene->static_frames) {
    static_ids.push_back(FrameId(frame));
    EXPECT_THAT(html, HasSubstr("<rect class=\"static\" data-frame=\"" +
                                std::to_string(FrameId(frame)) + "\""))
        << frame;
  }
  EXPECT_EQ(Count(html, "class=\"static\""),
            static_cast<int>(calibration.hygiene->static_frames.size()));
  EXPECT_THAT(html, HasSubstr("The tool rested in "));
  EXPECT_THAT(html, HasSubstr("static " + FormatFrameRanges(static_ids)));
  EXPECT_THAT(html, HasSubstr("the tip slipped on the post there"));
  EXPECT_THAT(html, HasSubstr(UsableText(estimate)));
  // The robust estimate's loss scale is drawn.
  ASSERT_TRUE(estimate.robust.used);
  EXPECT_THAT(html, HasSubstr("class=\"scale\""));
  EXPECT_THAT(html, HasSubstr(StringPrintf("loss scale %.3f mm",
                                           estimate.robust.loss.scale_mm)));

  // What the recording names is escaped.
  EXPECT_THAT(html,
              HasSubstr("&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt;"));
  EXPECT_THAT(html, HasSubstr("stylus &amp; co"));
  EXPECT_THAT(html, HasSubstr("a note with &lt;b&gt;markup&lt;/b&gt;"));
  EXPECT_THAT(html, Not(HasSubstr("<b>markup")));
}

TEST(PivotReportHtml, MarksRejectedFramesOfAMarkerRecording) {
  PivotScenario scenario;
  scenario.num_frames = 40;
  scenario.noise_sigma_mm = 0.1;
  scenario.outlier_fraction = 0.15;
  Rng rng = TrialRng(5, 0);
  const SyntheticPivot synthetic = GeneratePivotRecording(scenario, &rng);
  PivotRecording recording;
  recording.label = "EM probe";
  recording.source = "markers";
  recording.frames = synthetic.frames;
  const PivotCalibration calibration = CalibratePivot(recording);
  ASSERT_FALSE(calibration.estimate.rejected_frames.empty());
  const std::string html = PivotReportHtml(recording, calibration);
  ExpectWellFormed(html);
  EXPECT_THAT(html, HasSubstr("RMS marker distance (mm)"));
  for (const int frame : calibration.estimate.rejected_frames) {
    EXPECT_THAT(html, HasSubstr("<circle class=\"rejected\" data-frame=\"" +
                                std::to_string(frame) + "\""));
  }
  // The slipped frames the generator made are the ones rejected.
  for (const int frame : synthetic.outlier_frames) {
    EXPECT_TRUE(std::count(calibration.estimate.rejected_frames.begin(),
                           calibration.estimate.rejected_frames.end(), frame))
        << frame;
  }
}

TEST(PivotReportHtml, SaysWhenThereIsNoCovariance) {
  const PivotRecording recording = SlippedPoseRecording();
  PivotCalibration calibration = CalibratePivot(recording);
  calibration.estimate.honest.valid = false;
  calibration.estimate.tip = PointUncertainty();
  calibration.estimate.post = PointUncertainty();
  const std::string html = PivotReportHtml(recording, calibration);
  ExpectWellFormed(html);
  EXPECT_THAT(html, HasSubstr("post 95% radius not available"));
  EXPECT_THAT(html, HasSubstr("the post&#39;s 95% region is not available"));
  EXPECT_THAT(html, HasSubstr("the tip&#39;s 95% region is not available"));
  EXPECT_THAT(html, Not(HasSubstr("class=\"region\"")));
}

Rigid3 Rotated(const Vec3& axis, double deg) {
  Rigid3 pose = Rigid3::Identity();
  pose.linear() =
      Eigen::AngleAxisd(deg * M_PI / 180, axis.normalized()).toRotationMatrix();
  return pose;
}

TEST(PivotReportHtml, NamesTheLeastRotatedToolAxis) {
  // Turned +-20 degrees about x and y, 2 about z.
  std::vector<Rigid3> poses;
  for (const double deg : {0.0, 20.0, -20.0}) {
    poses.push_back(Rotated(Vec3::UnitX(), deg));
    poses.push_back(Rotated(Vec3::UnitY(), deg));
  }
  poses.push_back(Rotated(Vec3::UnitZ(), 2.0));
  const ToolAxisRotation rotation = MeasureToolAxisRotation(poses);
  EXPECT_NEAR(rotation.range_deg.x(), 40.0, 1e-9);
  EXPECT_NEAR(rotation.range_deg.y(), 40.0, 1e-9);
  EXPECT_NEAR(rotation.range_deg.z(), 2.0, 1e-9);
  EXPECT_EQ(rotation.hint, "rotate more about the tool's z axis");
  // In the first pose's tool frame: the same turns after a fixed rotation
  // about z move nothing between the axes.
  std::vector<Rigid3> turned;
  for (const Rigid3& pose : poses) {
    turned.push_back(Rotated(Vec3::UnitZ(), 70.0) * pose);
  }
  EXPECT_LE(
      (MeasureToolAxisRotation(turned).range_deg - rotation.range_deg).norm(),
      1e-9);
  // Every axis turned enough: no hint.
  poses.push_back(Rotated(Vec3::UnitZ(), 30.0));
  EXPECT_EQ(MeasureToolAxisRotation(poses).hint, "");
  EXPECT_EQ(MeasureToolAxisRotation({}).hint, "");
}

// A pose recording pivoting the tip (0, 0, -150), on the shaft's axis z,
// about the post (200, 200, 200) by the rotations `turn(u, v)` for u, v in
// [-1, 1], with 0.1 mm of noise.
template <typename Turn>
PivotRecording TurnedRecording(Turn turn) {
  Rng rng = TrialRng(3, 0);
  std::normal_distribution<double> noise;
  const Vec3 tip(0, 0, -150), post(200, 200, 200);
  PivotRecording recording;
  recording.label = "stylus";
  recording.source = "turned";
  for (int k = 0; k < 60; ++k) {
    Rigid3 pose = Rigid3::Identity();
    pose.linear() = turn(std::sin(0.37 * k), std::cos(0.23 * k));
    pose.translation() = post - pose.linear() * tip +
                         0.1 * Vec3(noise(rng), noise(rng), noise(rng));
    recording.poses.push_back(pose);
  }
  return recording;
}

Eigen::Matrix3d Turn(const Vec3& axis, double deg) {
  return Rotated(axis, deg).linear();
}

TEST(PivotReportHtml, HintsTheAxisThatNeedsRotation) {
  // Tilted about x, spun about the shaft, hardly turned about y.
  const PivotRecording spun = TurnedRecording([](double u, double v) {
    return Eigen::Matrix3d(Turn(Vec3::UnitX(), 25 * u) *
                           Turn(Vec3::UnitZ(), 25 * v));
  });
  const std::string html = PivotReportHtml(spun, CalibratePivot(spun));
  ExpectWellFormed(html);
  EXPECT_THAT(html,
              HasSubstr("<b>rotate more about the tool&#39;s y axis</b>"));
  EXPECT_THAT(html, HasSubstr("class=\"bar low\""));
  // Tilted about x and y, never spun about the shaft: nothing to hint.
  const PivotRecording tilted = TurnedRecording([](double u, double v) {
    return Eigen::Matrix3d(Turn(Vec3::UnitX(), 25 * u) *
                           Turn(Vec3::UnitY(), 25 * v));
  });
  const std::string plain = PivotReportHtml(tilted, CalibratePivot(tilted));
  ExpectWellFormed(plain);
  EXPECT_THAT(plain, Not(HasSubstr("rotate more")));
  EXPECT_THAT(plain, Not(HasSubstr("class=\"bar low\"")));
  EXPECT_THAT(plain, HasSubstr("least about z, the shaft&#39;s axis"));
  // Where pivot_live would hint the shaft's axis.
  std::vector<Rigid3> poses = tilted.poses;
  EXPECT_EQ(MeasureToolAxisRotation(poses).hint,
            "rotate more about the tool's z axis");
}

}  // namespace
}  // namespace ciscal
