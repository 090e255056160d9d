#ifndef CISCAL_CALIB_PIVOT_RECORDING_H_
#define CISCAL_CALIB_PIVOT_RECORDING_H_

#include <optional>
#include <string>
#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/core/pose_io.h"
#include "ciscal/solvers/registration/registration.h"

namespace ciscal {

// A spin recording of the tool (the tool twisted about its shaft with the
// tip in a divot), read as a pose recording.
struct SpinRecording {
  std::string path;                // as given
  std::string source;              // the path with its format
  std::vector<std::string> notes;  // of the reader (skipped frames, ...)
  std::vector<Rigid3> poses;
};

// A pivot recording as ciscal calibrates it: either the probe's markers per
// frame, or the tool's poses (a tracker's pose recording), in the
// coordinates the post is reported in.
struct PivotRecording {
  std::string label;   // e.g. "EM probe"
  std::string source;  // the file(s) it came from
  // Marker frames; for a pose recording, its markers when the tracker
  // exported them (NDI ToolTracker), else empty.
  std::vector<PointCloud> frames;
  std::vector<Rigid3> poses;  // pose recording; empty for markers
  // A pose recording with markers: the pose each of `frames` belongs to
  // (frames whose markers were not all seen have a pose only).
  std::vector<int> marker_poses;
  // The source's frame number of each pose (pose recordings skip frames),
  // ascending, and the user's id of it (ciscal/core/pose_io.h, frame_ids).
  std::vector<int> frame_numbers;
  std::vector<std::string> frame_ids;
  std::vector<std::string> notes;  // skipped frames, distortion fit, ...
  std::optional<Vec3> true_post;   // from an auxiliary file, when known
  // A spin recording of the same tool, for the full tool-tip frame.
  std::optional<SpinRecording> spin;

  bool is_pose_recording() const { return !poses.empty(); }
  // Frame indices into `poses` as the source numbers them (pose recordings
  // skip frames; without frame_numbers, the indices themselves).
  std::vector<int> SourceFrames(std::vector<int> indices) const;
};

// Where a pivot recording comes from: exactly one of `empivot` (optionally
// corrected for EM distortion with `calreadings` and `calbody`),
// `optpivot` with `calbody` (optical markers mapped into EM base
// coordinates), or `poses` (a file or folder of any pose format, read with
// `pose`); and optionally a `spin` recording, read as `poses` is.
struct PivotRecordingSource {
  std::string empivot;
  std::string optpivot;
  std::string calbody;
  std::string calreadings;
  std::string poses;
  PoseReadOptions pose;
  std::string spin;

  // The files and folders it names, in the order above (what an output
  // must not overwrite).
  std::vector<std::string> Paths() const;
};

// Reads the recording: markers are registered frame by frame with
// `registration` where the reading needs poses (the optical probe into EM
// base coordinates, the distortion fit). Throws InputError unless exactly
// one recording is named, or on a bad file.
PivotRecording ReadPivotRecording(
    const PivotRecordingSource& source,
    RegistrationMethod registration = RegistrationMethod::kHorn);

// The pose recording at `path` (no quality check).
PivotRecording ReadPosePivotRecording(const std::string& path,
                                      const PoseReadOptions& options = {});

// The recordings of a PA1 file root: the EM probe as measured, the EM probe
// corrected for distortion (fitted on the calibration frames), and the
// optical probe; with the auxiliary file's true posts when
// <root>-auxilliary1.txt exists.
std::vector<PivotRecording> ReadPa1PivotRecordings(
    const std::string& root,
    RegistrationMethod registration = RegistrationMethod::kHorn);

// The recording a landmark-digitizing run segments and solves: a pose
// recording's poses, or a marker recording's poses registered from its
// markers (EstimateProbePoses: the tip in its probe frame). With `markers`,
// only the poses that have markers, frames numbered as in the source;
// InputError when the recording has none.
PivotRecording DigitizationRecording(PivotRecording recording, bool markers,
                                     RegistrationMethod registration);

}  // namespace ciscal

#endif  // CISCAL_CALIB_PIVOT_RECORDING_H_
