// compare_app: every pivot calibration method on one data set, side by side.

#include <gflags/gflags.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "apps/app_main.h"
#include "apps/course_report.h"
#include "apps/pa2_compare.h"
#include "apps/pivot_flags.h"
#include "ciscal/calib/pivot_report.h"
#include "ciscal/core/error.h"
#include "ciscal/core/text_reader.h"
#include "ciscal/solvers/optim/robust_loss.h"

DEFINE_string(methods, "all",
              "Comma-separated pivot method ids "
              "(ciscal/solvers/methods/pivot_methods.cc), "
              "or all; methods that need the markers are left out for a "
              "pose recording.");
DEFINE_string(losses, "trivial,huber,softl1,cauchy,arctan,tolerant,tukey",
              "Comma-separated robust losses to run with each Ceres model.");
DEFINE_bool(pa2, false,
            "The file root is a PA2 set: run the navigation in CT per "
            "method and compare it with the truth.");
DEFINE_int32(timing_runs, 5,
             "Each method runs this many times; the median time is shown.");

namespace ciscal {
namespace {

struct Row {
  std::string name;
  PivotEstimate estimate;
  double milliseconds = 0.0;
  std::string refused;  // the method's InputError, if it refused the data
};

// Runs `method` FLAGS_timing_runs times and keeps the median wall time.
Row RunMethod(const PivotRecording& input, const PivotMethodInfo& method,
              const PivotCalibrationOptions& options) {
  Row row;
  row.name = PivotMethodRowName(method, options);
  std::vector<double> times;
  for (int i = 0; i < FLAGS_timing_runs; ++i) {
    const auto start = std::chrono::steady_clock::now();
    try {
      row.estimate = EstimatePivotFromRecording(input, method, options);
    } catch (const InputError& error) {
      // One method refusing the data (e.g. a loss that rejects nearly every
      // frame) does not stop the comparison.
      row.refused = error.what();
      return row;
    }
    times.push_back(std::chrono::duration<double, std::milli>(
                        std::chrono::steady_clock::now() - start)
                        .count());
  }
  std::nth_element(times.begin(), times.begin() + times.size() / 2,
                   times.end());
  row.milliseconds = times[times.size() / 2];
  return row;
}

std::string Fixed4(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.4f", value);
  return text;
}

void PrintTable(const PivotRecording& input, const std::vector<Row>& rows) {
  std::printf("\n%s (%s, %zu frames)\n", input.label.c_str(),
              input.source.c_str(),
              input.poses.empty() ? input.frames.size() : input.poses.size());
  for (const std::string& note : input.notes) {
    std::printf("  %s\n", note.c_str());
  }
  std::printf("%-18s %28s %28s %8s %8s %8s %8s %5s %8s", "method", "post (mm)",
              "tip (mm)", "tip-post", "markers", "post sd", "post r95", "rej",
              "time ms");
  if (input.true_post) std::printf(" %9s", "error mm");
  std::printf("\n");
  for (const Row& row : rows) {
    if (!row.refused.empty()) {
      std::printf("%-18s refused: %s\n", row.name.c_str(), row.refused.c_str());
      continue;
    }
    const PivotEstimate& e = row.estimate;
    const Vec3& p = e.pivot.post;
    const Vec3& t = e.pivot.tip;
    // Dashes: a residual the method does not have, or no covariance.
    const bool markers = e.residual == PivotResidual::kMarkerDistance;
    const std::string rms = Fixed4(e.pivot.rms_mm);
    const bool valid = e.post.valid;
    std::printf(
        "%-18s %9.3f %9.3f %9.3f %9.3f %9.3f %9.3f %8s %8s %8s "
        "%8s %5zu %8.3f",
        row.name.c_str(), p.x(), p.y(), p.z(), t.x(), t.y(), t.z(),
        markers ? "-" : rms.c_str(), markers ? rms.c_str() : "-",
        valid ? Fixed4(std::sqrt(e.post.covariance.trace())).c_str() : "-",
        valid ? Fixed4(PostRadius95(e)).c_str() : "-", e.rejected_frames.size(),
        row.milliseconds);
    if (input.true_post) std::printf(" %9.4f", (p - *input.true_post).norm());
    std::printf("\n");
  }
}

int Run(const std::vector<std::string>& args) {
  if (args.size() > 1) {
    throw InputError("expected at most one file root (see --help)");
  }
  CheckFlagRange("timing_runs", FLAGS_timing_runs, 1, 1000);
  CalibrationOptions calibration = CalibrationOptionsFromFlags();
  RecordingOptionsFromFlags(&calibration);
  calibration.Validate();
  const PivotRecordingSource source = RecordingSourceFromFlags();
  // The options as the methods take them, the tracker resolved for the
  // kind of recording.
  const PivotCalibrationOptions base =
      MethodOptions(calibration, args.empty() && !source.poses.empty());
  std::vector<const PivotMethodInfo*> methods;
  if (FLAGS_methods == "all") {
    for (const PivotMethodInfo& method : PivotMethods()) {
      methods.push_back(&method);
    }
  } else {
    for (const std::string& id : SplitAndTrim(FLAGS_methods, ',')) {
      methods.push_back(&FindPivotMethod(id));
    }
  }
  std::vector<LossType> losses;
  for (const std::string& loss : SplitAndTrim(FLAGS_losses, ',')) {
    losses.push_back(ParseLossType(loss));
  }
  // A PA2 set: the whole navigation pipeline per method, against the truth.
  if (FLAGS_pa2) {
    if (args.size() != 1) throw InputError("--pa2 needs one file root");
    Pa2Options pa2;
    pa2.calibration = base;
    ComparePa2(args[0], Pa2Variants(pa2, methods, losses));
    return 0;
  }
  const std::vector<PivotRecording> inputs =
      args.empty() ? std::vector<PivotRecording>{ReadPivotRecording(
                         source, base.registration)}
                   : ReadPa1PivotRecordings(args[0], base.registration);
  for (const PivotRecording& recording : inputs) {
    if (recording.is_pose_recording()) {
      CheckPoseRecordingQuality(recording.poses, calibration);
    }
  }
  std::printf(
      "tip-post: RMS over the frames of |F_k tip - post|; markers: RMS "
      "marker distance of the marker model; post sd: sqrt(trace) of the "
      "post covariance; post r95: its 95%% ellipsoid's largest semi-axis; "
      "rej: frames the method rejected; loss scale %.3g mm\n",
      base.refine.loss.scale_mm);
  for (const PivotRecording& input : inputs) {
    std::vector<Row> rows;
    for (const PivotMethodInfo* method : methods) {
      if (!input.poses.empty() && method->needs == PivotInputKind::kMarkers) {
        continue;
      }
      if (!method->takes_loss) {
        rows.push_back(RunMethod(input, *method, base));
        continue;
      }
      for (LossType loss : losses) {
        PivotCalibrationOptions options = base;
        options.refine.loss.type = loss;
        rows.push_back(RunMethod(input, *method, options));
      }
    }
    PrintTable(input, rows);
  }
  return 0;
}

}  // namespace
}  // namespace ciscal

int main(int argc, char** argv) {
  return ciscal::AppMain(
      argc, argv,
      "Runs every pivot calibration method on one data set and prints a "
      "table: post, tip, residual RMS, post standard deviation, run time, "
      "and the error against the true post when an auxiliary file gives "
      "it.\n"
      "Usage: compare_app <fileroot>   (both probes of a PA1 data set)\n"
      "       compare_app --empivot=FILE [--calreadings=FILE --calbody=FILE]\n"
      "                 | --optpivot=FILE --calbody=FILE | --poses=PATH",
      ciscal::Run);
}
