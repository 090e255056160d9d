#include "ciscal/calib/pivot_recording.h"

#include <cmath>
#include <fstream>
#include <utility>

#include "ciscal/core/error.h"
#include "ciscal/core/pa1_io.h"
#include "ciscal/pa1/pa1_pipeline.h"
#include "ciscal/solvers/pivot/probe_poses.h"

namespace ciscal {
namespace {

// Marker frames of the EM probe corrected with a distortion map fitted on
// the calibration frames; the fit and the extrapolation go into the notes.
void CorrectEmDistortion(const CalBody& calbody,
                         const std::vector<CalFrame>& calreadings,
                         RegistrationMethod registration,
                         PivotRecording* recording) {
  EmCorrection correction =
      CorrectEmPivot(calbody, calreadings, recording->frames, registration);
  const CorrectedFrames& corrected = correction.empivot;
  std::string description = DescribeDistortionFit(correction.fit);
  description.pop_back();  // the final newline
  recording->notes.push_back(description);
  if (correction.fit.degree > 0 && corrected.num_outside > 0) {
    recording->notes.push_back(
        std::to_string(corrected.num_outside) + " of " +
        std::to_string(corrected.num_points) +
        " markers lie outside the calibration volume (extrapolated), up to " +
        std::to_string(
            static_cast<int>(std::lround(corrected.max_outside_mm))) +
        " mm from it");
  }
  recording->frames = std::move(correction.empivot.frames);
}

PivotRecording ReadMarkerRecording(const PivotRecordingSource& source,
                                   RegistrationMethod registration) {
  PivotRecording recording;
  if (!source.empivot.empty()) {
    recording.label = "EM probe";
    recording.source = source.empivot;
    recording.frames = ReadEmPivot(source.empivot).frames;
    if (!source.calreadings.empty()) {
      if (source.calbody.empty()) {
        throw InputError("--calreadings needs --calbody=FILE");
      }
      recording.label = "EM probe, distortion-corrected";
      recording.source += " corrected with " + source.calreadings;
      CorrectEmDistortion(ReadCalBody(source.calbody),
                          ReadCalReadings(source.calreadings), registration,
                          &recording);
    }
    return recording;
  }
  if (source.calbody.empty()) {
    throw InputError("--optpivot needs --calbody=FILE (the EM base markers)");
  }
  recording.label = "optical probe";
  recording.source = source.optpivot + " with " + source.calbody;
  recording.frames = OpticalProbeInEmBase(
      ReadCalBody(source.calbody), ReadOptPivot(source.optpivot), registration);
  return recording;
}

}  // namespace

std::vector<int> PivotRecording::SourceFrames(std::vector<int> indices) const {
  if (frame_numbers.empty()) return indices;
  for (int& frame : indices) frame = frame_numbers[frame];
  return indices;
}

std::vector<std::string> PivotRecordingSource::Paths() const {
  std::vector<std::string> paths;
  for (const std::string* path :
       {&poses, &empivot, &optpivot, &calbody, &calreadings, &spin}) {
    if (!path->empty()) paths.push_back(*path);
  }
  return paths;
}

PivotRecording ReadPosePivotRecording(const std::string& path,
                                      const PoseReadOptions& options) {
  PoseRecording poses = ReadPoseRecording(path, options);
  PivotRecording recording;
  recording.label = "tool";
  recording.source =
      path + " (" + PoseFormatName(poses.format) +
      (poses.transform_name.empty() ? "" : ", " + poses.transform_name) +
      (poses.tool_name.empty() ? "" : ", tool " + poses.tool_name) + ")";
  const std::string skipped = DescribeSkipped(poses);
  if (!skipped.empty()) recording.notes.push_back(skipped);
  recording.poses = std::move(poses.poses);
  recording.frames = std::move(poses.markers);
  recording.marker_poses = std::move(poses.marker_poses);
  recording.frame_numbers = std::move(poses.frame_indices);
  recording.frame_ids = std::move(poses.frame_ids);
  recording.notes.insert(recording.notes.end(), poses.notes.begin(),
                         poses.notes.end());
  return recording;
}

PivotRecording ReadPivotRecording(const PivotRecordingSource& source,
                                  RegistrationMethod registration) {
  const int given = !source.empivot.empty() + !source.optpivot.empty() +
                    !source.poses.empty();
  if (given != 1) {
    throw InputError(
        "give exactly one recording: --empivot=FILE, --optpivot=FILE with "
        "--calbody=FILE, or --poses=FILE_OR_DIR");
  }
  PivotRecording recording =
      source.poses.empty() ? ReadMarkerRecording(source, registration)
                           : ReadPosePivotRecording(source.poses, source.pose);
  if (!source.spin.empty()) {
    PivotRecording spin = ReadPosePivotRecording(source.spin, source.pose);
    recording.spin = SpinRecording{
        source.spin, spin.source, std::move(spin.notes), std::move(spin.poses)};
  }
  return recording;
}

std::vector<PivotRecording> ReadPa1PivotRecordings(
    const std::string& root, RegistrationMethod registration) {
  const Pa1Input data = ReadPa1Input(root);
  std::vector<PivotRecording> recordings(3);
  recordings[0].label = "EM probe";
  recordings[0].source = root + "-empivot.txt";
  recordings[0].frames = data.empivot.frames;
  recordings[1] = recordings[0];
  recordings[1].label = "EM probe, distortion-corrected";
  recordings[1].source += " corrected with " + root + "-calreadings.txt";
  CorrectEmDistortion(data.calbody, data.calreadings, registration,
                      &recordings[1]);
  recordings[2].label = "optical probe";
  recordings[2].source = root + "-optpivot.txt";
  recordings[2].frames =
      OpticalProbeInEmBase(data.calbody, data.optpivot, registration);
  const std::string auxiliary = root + "-auxilliary1.txt";
  if (std::ifstream(auxiliary).good()) {
    const Auxiliary truth = ReadAuxiliary(auxiliary);
    recordings[0].true_post = truth.em_post_actual;
    recordings[1].true_post = truth.em_post_actual;
    recordings[2].true_post = truth.opt_post_actual;
  }
  return recordings;
}

PivotRecording DigitizationRecording(PivotRecording recording, bool markers,
                                     RegistrationMethod registration) {
  if (markers && recording.frames.empty()) {
    throw InputError(
        "--model=markers needs the markers (--empivot, --optpivot, or an NDI "
        "CSV with marker columns); " +
        recording.source + " has none");
  }
  if (recording.poses.empty()) {
    recording.poses = EstimateProbePoses(recording.frames, registration).poses;
  } else if (markers) {
    PivotRecording with_markers = recording;
    with_markers.poses.clear();
    with_markers.frame_numbers.clear();
    with_markers.frame_ids.clear();
    for (int pose : recording.marker_poses) {
      with_markers.poses.push_back(recording.poses[pose]);
      if (!recording.frame_numbers.empty()) {
        with_markers.frame_numbers.push_back(recording.frame_numbers[pose]);
      }
      if (!recording.frame_ids.empty()) {
        with_markers.frame_ids.push_back(recording.frame_ids[pose]);
      }
    }
    return with_markers;
  }
  return recording;
}

}  // namespace ciscal
