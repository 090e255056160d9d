// The honesty of the claimed uncertainty on a real recording without ground
// truth: the recording is split into contiguous parts (halves,
// quarters), each part is calibrated alone, and the parts' posts are
// compared with their own claimed sigmas
// (ciscal/solvers/uncertainty/split_consistency.h). About 1 is honest; today's
// independent-frame sigmas give 5.8-22.
//
//   real_recording --poses=../shared/data/real/sksurgery-pivot-1151

#include <gflags/gflags.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "apps/app_main.h"
#include "ciscal/core/error.h"
#include "ciscal/core/pose_io.h"
#include "ciscal/core/string_util.h"
#include "ciscal/core/text_reader.h"
#include "ciscal/solvers/estimators/pivot_robust.h"
#include "ciscal/solvers/methods/pivot_methods.h"
#include "ciscal/solvers/pivot/pivot_types.h"
#include "ciscal/solvers/uncertainty/pivot_correlated_covariance.h"
#include "ciscal/solvers/uncertainty/split_consistency.h"
#include "ciscal/solvers/uncertainty/tracker_error_model.h"

DEFINE_string(poses, "../shared/data/real/sksurgery-pivot-1151",
              "the pose recording (file or folder)");
DEFINE_string(parts, "1,2,4", "numbers of contiguous parts to split into");
DEFINE_string(tracker, "polaris_spectra",
              "tracker whose stated accuracy models its error field");
DEFINE_int32(repeats, 21, "runs per timed stage (the median is printed)");
DEFINE_double(tracker_accuracy_mm, -1.0,
              "tracker 3D RMS accuracy (mm); negative: --tracker's");

namespace ciscal {
namespace {

using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start)
      .count();
}

TrackerErrorModel FlagTracker() {
  TrackerErrorModel tracker;
  tracker.accuracy_mm = FLAGS_tracker_accuracy_mm >= 0.0
                            ? FLAGS_tracker_accuracy_mm
                            : TrackerAccuracyMm(FLAGS_tracker);
  return tracker;
}

// The default as pivot_app runs it: told the tracker.
RobustPivotOptions RobustDefault() {
  RobustPivotOptions options;
  options.tracker = FlagTracker();
  return options;
}

struct Method {
  std::string name;
  PoseCalibration solve;
};

const std::vector<Method>& Methods() {
  static const std::vector<Method> methods = {
      {"closed form",
       [](const std::vector<Rigid3>& poses) {
         return std::make_pair(
             EstimatePivotFromPoses(FindPivotMethod("algebraic"), poses),
             LossOptions{});
       }},
      {"robust default (pivot_robust.h)",
       [](const std::vector<Rigid3>& poses) {
         const RobustPivotEstimate r =
             EstimatePivotRobustFromPoses(poses, RobustDefault());
         return std::make_pair(r.estimate, r.loss);
       }},
      {"pose cauchy 1 mm",
       [](const std::vector<Rigid3>& poses) {
         PivotCalibrationOptions options;
         options.refine.loss = {LossType::kCauchy, 1.0, 1.0};
         return std::make_pair(
             EstimatePivotFromPoses(FindPivotMethod("pose"), poses, options),
             options.refine.loss);
       }},
  };
  return methods;
}

std::vector<int> ParseCounts(const std::string& text) {
  std::vector<int> counts;
  for (const std::string& item : SplitAndTrim(text, ',')) {
    uint64_t count = 0;
    if (!ParseUnsignedInteger(item, &count) || count < 1 || count > 100) {
      throw InputError("--parts: '" + item +
                       "' is not a whole number between 1 and 100");
    }
    counts.push_back(static_cast<int>(count));
  }
  return counts;
}

int Run() {
  CheckFlagRange("repeats", FLAGS_repeats, 1, 1000);
  if (!(FLAGS_tracker_accuracy_mm < 0.0)) {  // negative: the tracker's own
    CheckFlagRange("tracker_accuracy_mm", FLAGS_tracker_accuracy_mm, 0.0,
                   100.0);
  }
  const std::vector<int> part_counts = ParseCounts(FLAGS_parts);
  const PoseRecording recording = ReadPoseRecording(FLAGS_poses);
  const std::vector<Rigid3>& poses = recording.poses;
  const TrackerErrorModel tracker = FlagTracker();
  std::printf(
      "%s: %zu poses; tracker error %.3f mm RMS, correlation length %.0f "
      "mm\n",
      FLAGS_poses.c_str(), poses.size(), tracker.accuracy_mm,
      tracker.correlation_length_mm);
  std::printf(
      "scatter / sigma = sqrt(sum_parts sum_axes ((p_i - pbar_w) / "
      "sigma_i)^2 / (3 (K - 1))); honest sigmas give about 1\n");
  // Speed on the whole recording: median of --repeats runs of each stage.
  auto median_ms = [](const std::function<void()>& work) {
    std::vector<double> times;
    for (int i = 0; i < FLAGS_repeats; ++i) {
      const auto start = Clock::now();
      work();
      times.push_back(Ms(start));
    }
    std::sort(times.begin(), times.end());
    return std::make_pair(times[times.size() / 2], times.front());
  };
  const RobustPivotEstimate robust =
      EstimatePivotRobustFromPoses(poses, RobustDefault());
  const auto fit =
      median_ms([&] { EstimatePivotRobustFromPoses(poses, RobustDefault()); });
  const auto hac = median_ms([&] {
    PoseModelCorrelatedUncertainty(poses, robust.estimate, robust.loss);
  });
  const auto field = median_ms([&] {
    TrackerErrorCovariance(poses, robust.estimate, robust.loss, tracker);
  });
  std::printf(
      "speed on %zu frames, median (min) of %d runs: robust default %.2f "
      "(%.2f) ms, correlation-aware covariance %.2f (%.2f) ms, tracker "
      "error %.2f (%.2f) ms\n",
      poses.size(), FLAGS_repeats, fit.first, fit.second, hac.first, hac.second,
      field.first, field.second);
  for (const Method& method : Methods()) {
    std::printf("\n%s\n", method.name.c_str());
    for (int k : part_counts) {
      const std::vector<PartCalibration> parts =
          CalibrateParts(poses, k, method.solve, tracker);
      for (const PartCalibration& part : parts) {
        const Vec3& post = part.estimate.pivot.post;
        const Vec3& iid = part.estimate.post.sigma_mm;
        const CorrelatedPivotUncertainty& within = part.honest.within;
        const Vec3& total = part.honest.post.sigma_mm;
        std::printf(
            "  frames %4d-%4d post %9.3f %9.3f %9.3f  sigma iid %.3f %.3f "
            "%.3f  within %.3f %.3f %.3f  total %.3f %.3f %.3f  L %3d rho "
            "%.3f Neff %5.1f rejected %4zu\n",
            part.begin, part.end - 1, post.x(), post.y(), post.z(), iid.x(),
            iid.y(), iid.z(), within.post.sigma_mm.x(),
            within.post.sigma_mm.y(), within.post.sigma_mm.z(), total.x(),
            total.y(), total.z(), within.bandwidth_frames,
            within.lag1_autocorrelation, within.effective_frames,
            part.estimate.rejected_frames.size());
      }
      if (k >= 2) {
        const SplitScatters s = SplitScattersOf(parts);
        std::printf(
            "  %d parts: scatter / sigma  iid %.2f  within %.2f  total "
            "%.2f\n",
            k, s.iid, s.within, s.total);
      }
    }
  }
  return 0;
}

}  // namespace
}  // namespace ciscal

int main(int argc, char** argv) {
  return ciscal::AppMainFlagsOnly(
      argc, argv,
      "The honesty of the claimed uncertainty on a real recording: the "
      "scatter of contiguous parts' estimates against their sigmas.\n"
      "Usage: real_recording [--poses=DIR] [--parts=1,2,4] [--repeats=21] "
      "[--tracker=NAME | --tracker_accuracy_mm=MM]",
      [] { return ciscal::Run(); });
}
