// The library's calibration call gives exactly what pivot_app prints: the
// default estimate of CalibratePivot(ReadPivotRecording(...), {}) against
// pivot_app with no flags, on the shared real recording, the NDI sample and
// the course's PA1 sets.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include "ciscal/calib/pivot_calibration.h"
#include "ciscal/calib/pivot_recording.h"
#include "ciscal/calib/pivot_report.h"
#include "ciscal/core/error.h"
#include "ciscal/sim/random.h"
#include "ciscal/sim/synthetic.h"
#include "test_support.h"

namespace ciscal {
namespace {

using ::testing::HasSubstr;

// The numbers of a JSON array field "name": [a, b, c] in pivot_app's report.
Vec3 JsonVector(const std::string& json, const std::string& name) {
  const std::regex field("\"" + name +
                         "\": \\[([^,\\]]+), ([^,\\]]+), ([^,\\]]+)\\]");
  std::smatch match;
  EXPECT_TRUE(std::regex_search(json, match, field)) << name << " in " << json;
  if (match.size() != 4) return Vec3::Constant(NAN);
  return Vec3(std::stod(match[1]), std::stod(match[2]), std::stod(match[3]));
}

// pivot_app with no options but the recording's, against the library's
// default call on the same source.
void ExpectLibraryEqualsPivotApp(const std::string& flags,
                                 const PivotRecordingSource& source) {
  const CommandResult app =
      RunCommand(std::string(CISCAL_PIVOT_APP) + " --format=json " + flags);
  ASSERT_EQ(app.exit_code, 0) << app.output();
  const PivotRecording recording = ReadPivotRecording(source);
  const PivotCalibration calibration = CalibratePivot(recording, {});
  const PivotResult& pivot = calibration.estimate.pivot;
  EXPECT_LE((pivot.tip - JsonVector(app.out, "tip")).norm(), 1e-12);
  EXPECT_LE((pivot.post - JsonVector(app.out, "post")).norm(), 1e-12);
  // Not only the estimate: the whole report, uncertainty and notes too.
  EXPECT_EQ(PivotReportJson(recording, calibration), app.out);
}

TEST(CalibratePivot, DefaultIsPivotAppsOnTheRealRecording) {
  const std::string real = RealPivotRecordingDir();
  if (real.empty()) GTEST_SKIP() << "no shared real recording";
  PivotRecordingSource source;
  source.poses = real;
  ExpectLibraryEqualsPivotApp("--poses='" + real + "'", source);
}

TEST(CalibratePivot, DefaultIsPivotAppsOnTheNdiSample) {
  const std::string pa1 = CourseDataDir();
  const std::string csv = pa1 + "/../formats/ndi-tooltracker-two-tools.csv";
  if (pa1.empty() || !PathExists(csv)) GTEST_SKIP() << "no " << csv;
  PivotRecordingSource source;
  source.poses = csv;
  source.pose.tool = "Port 2";
  ExpectLibraryEqualsPivotApp("--poses='" + csv + "' --tool='Port 2'", source);
}

TEST(CalibratePivot, DefaultIsPivotAppsOnAPa1Set) {
  const std::string pa1 = CourseDataDir();
  if (pa1.empty()) GTEST_SKIP() << "no course data";
  const std::string root = pa1 + "/pa1-debug-c";
  PivotRecordingSource em;
  em.empivot = root + "-empivot.txt";
  ExpectLibraryEqualsPivotApp("--empivot='" + em.empivot + "'", em);
  PivotRecordingSource corrected = em;
  corrected.calreadings = root + "-calreadings.txt";
  corrected.calbody = root + "-calbody.txt";
  ExpectLibraryEqualsPivotApp("--empivot='" + em.empivot + "' --calreadings='" +
                                  corrected.calreadings + "' --calbody='" +
                                  corrected.calbody + "'",
                              corrected);
  PivotRecordingSource optical;
  optical.optpivot = root + "-optpivot.txt";
  optical.calbody = corrected.calbody;
  ExpectLibraryEqualsPivotApp("--optpivot='" + optical.optpivot +
                                  "' --calbody='" + optical.calbody + "'",
                              optical);
}

TEST(CalibratePivot, DefaultsAreTheRobustEstimate) {
  const CalibrationOptions options;
  EXPECT_EQ(options.method, "robust");
  EXPECT_EQ(options.pivot.refine.loss.type, LossType::kArctan);
  EXPECT_TRUE(options.pivot.robust.auto_scale);
  EXPECT_EQ(CalibrationMethod(options, /*pose_recording=*/true).id,
            std::string("robust_pose"));
  EXPECT_EQ(CalibrationMethod(options, /*pose_recording=*/false).id,
            std::string("robust_markers"));
  EXPECT_EQ(MethodOptions(options, true).tracker.accuracy_mm, 0.25);
  EXPECT_EQ(MethodOptions(options, false).tracker.accuracy_mm, 0.0);
}

TEST(CalibratePivot, RefusesBadOptionsAndRecordings) {
  CalibrationOptions options;
  options.method = "nonsense";
  EXPECT_THAT([&] { options.Validate(); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("unknown")));
  options = CalibrationOptions();
  options.tracker = "nonsense";
  EXPECT_THROW(options.Validate(), InputError);
  options = CalibrationOptions();
  options.min_translation_mm = NAN;
  EXPECT_THROW(options.Validate(), InputError);
  // A tracker field that would overflow its modes (these aborted before).
  for (const double accuracy_mm :
       std::vector<double>{1e60, NAN, -1.0, INFINITY}) {
    options = CalibrationOptions();
    options.tracker.clear();
    options.pivot.tracker.accuracy_mm = accuracy_mm;
    EXPECT_THAT([&] { options.Validate(); },
                ::testing::ThrowsMessage<InputError>(
                    HasSubstr("tracker accuracy must be between 0 and 100 mm")))
        << accuracy_mm;
  }
  for (const double length_mm : std::vector<double>{1e-100, 0.0, NAN, 1e300}) {
    options = CalibrationOptions();
    options.pivot.tracker.correlation_length_mm = length_mm;
    EXPECT_THAT([&] { options.Validate(); },
                ::testing::ThrowsMessage<InputError>(HasSubstr(
                    "correlation length must be between 1 and 1e6 mm")))
        << length_mm;
  }
  EXPECT_THAT([] { ReadPivotRecording(PivotRecordingSource()); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("give exactly one recording")));
  // A static pose recording is refused before solving.
  PivotRecording still;
  still.poses.assign(50, Rigid3::Identity());
  EXPECT_THROW(CalibratePivot(still), InputError);
}

// The text report names rejected frames by the source's numbers when the
// frame ids are not numbers (file names): the numbers it holds already, not
// looked up again by index.
TEST(PivotReport, RejectedFramesOfARecordingWithNamedFrames) {
  PivotScenario scenario;
  scenario.num_frames = 40;
  scenario.outlier_fraction = 0.1;
  Rng rng = TrialRng(7, 0);
  const SyntheticPivot synthetic = GeneratePivotRecording(scenario, &rng);
  std::normal_distribution<double> noise;
  PivotRecording recording;
  recording.label = "tool";
  recording.source = "named frames";
  for (size_t k = 0; k < synthetic.poses.size(); ++k) {
    Rigid3 pose = synthetic.poses[k];
    pose.translation() += 0.1 * Vec3(noise(rng), noise(rng), noise(rng));
    if (std::find(synthetic.outlier_frames.begin(),
                  synthetic.outlier_frames.end(),
                  static_cast<int>(k)) != synthetic.outlier_frames.end()) {
      pose.translation() += Vec3(15, 0, 0);
    }
    recording.poses.push_back(pose);
    recording.frame_numbers.push_back(1000000 + 10 * static_cast<int>(k));
    recording.frame_ids.push_back("frame_" + std::to_string(k) + ".txt");
  }
  const PivotCalibration calibration = CalibratePivot(recording);
  ASSERT_FALSE(calibration.estimate.rejected_frames.empty());
  const std::string text = PivotReportText(recording, calibration);
  const int first = calibration.estimate.rejected_frames.front();
  EXPECT_GE(first, 1000000);
  EXPECT_THAT(text, HasSubstr(std::to_string(first)));
  EXPECT_THAT(text, HasSubstr("(frame numbers; rejected_frame_ids in the JSON "
                              "names them)"));
}

}  // namespace
}  // namespace ciscal
