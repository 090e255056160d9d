#ifndef CISCAL_APPS_PIVOT_INPUT_H_
#define CISCAL_APPS_PIVOT_INPUT_H_

#include <optional>
#include <string>
#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/pivot_methods.h"
#include "ciscal/solvers/registration.h"

namespace ciscal {

// A pivot recording as the apps take it: either the probe's markers per
// frame, or the tool's poses (a tracker's pose recording), in the
// coordinates the post is reported in.
struct PivotInput {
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
  // ascending, and the user's id of it (core/pose_io.h, frame_ids).
  std::vector<int> frame_numbers;
  std::vector<std::string> frame_ids;
  std::vector<std::string> notes;  // skipped frames, distortion fit, ...
  std::optional<Vec3> true_post;   // from an auxiliary file, when known
};

// The recording named by the shared flags: --empivot (optionally corrected
// for EM distortion with --calreadings and --calbody), --optpivot with
// --calbody (optical markers mapped into EM base coordinates), or --poses
// (--pose_format, --transform). Throws InputError unless exactly one is
// given, or when a pose recording fails the quality check.
PivotInput PivotInputFromFlags(RegistrationMethod registration);

// The pose recording at `path`, read with the shared flags --pose_format,
// --transform and --tool (as --poses; no quality check).
PivotInput ReadPoseInput(const std::string& path);

// Refuses a static or barely rotated pose recording before solving
// (--min_rotation_deg, --min_translation_mm): throws InputError.
void CheckPoseRecordingQuality(const std::vector<Rigid3>& poses);

// The recordings of a PA1 file root: the EM probe as measured, the EM probe
// corrected for distortion (fitted on the calibration frames), and the
// optical probe; with the auxiliary file's true posts when
// <root>-auxilliary1.txt exists.
std::vector<PivotInput> PivotInputsFromFileRoot(
    const std::string& root, RegistrationMethod registration);

// Runs `method` on the input's markers or poses, rejected frames numbered
// as in the source. The marker model on a pose recording with markers runs
// on the frames that have them, and reports the tip in the tool frame of the
// tracker's poses.
PivotEstimate EstimatePivotFromInput(const PivotInput& input,
                                     const PivotMethodInfo& method,
                                     const PivotCalibrationOptions& options);

// The recording a landmark-digitizing run (pivot_app --pivots) segments
// and solves: a pose recording's poses, or a marker recording's poses
// registered from its markers (EstimateProbePoses: the tip in its probe
// frame). With `markers`, only the poses that have markers, frames
// numbered as in the source; InputError when the recording has none.
PivotInput DigitizationInput(PivotInput input, bool markers,
                             RegistrationMethod registration);

// The shared flags --registration, --loss, --loss_scale, --loss_scale2,
// --noise_sigma, --max_iterations, --min_rotation_deg copied into the
// options (names parsed; the library validates the values).
PivotCalibrationOptions CalibrationOptionsFromFlags();

}  // namespace ciscal

#endif  // CISCAL_APPS_PIVOT_INPUT_H_
