#ifndef CISCAL_APPS_PIVOT_FLAGS_H_
#define CISCAL_APPS_PIVOT_FLAGS_H_

#include <optional>
#include <string>
#include <vector>

#include "ciscal/calib/calibration_output.h"
#include "ciscal/calib/pivot_calibration.h"
#include "ciscal/calib/pivot_recording.h"

// The flags the pivot calibration programs share: each is a field of the
// library's options, and its default is read from CalibrationOptions{}.
// They are defined in four files, one per group below, so that a program
// has (and --help lists) only the groups whose functions it calls.

namespace ciscal {

// calibration_flags.cc: --registration, --loss, --loss_scale,
// --loss_scale2, --seed, --noise_sigma, --max_iterations,
// --min_rotation_deg, --min_translation_mm, --tracker,
// --tracker_accuracy_mm, --tracker_correlation_mm copied into the options
// (names parsed; CalibrationOptions::Validate checks the values).
CalibrationOptions CalibrationOptionsFromFlags();

// method_flags.cc: --method and --model.
void MethodFromFlags(CalibrationOptions* options);

// recording_flags.cc: --empivot, --optpivot, --calbody, --calreadings,
// --poses, --pose_format, --transform, --tool, --spin; and --min_spin_deg
// into the options.
PivotRecordingSource RecordingSourceFromFlags();
void RecordingOptionsFromFlags(CalibrationOptions* options);

// output_flags.cc: --output, --output_format (else from the extension),
// --from_frame, --to_frame, checked against `inputs` before anything is
// computed (CheckOutputRequest); nullopt without --output.
std::optional<OutputRequest> OutputRequestFromFlags(
    const std::vector<std::string>& inputs);

// The command line of a program that prints a report and reads no
// positional argument: throws InputError on an argument, or on a --format
// other than text or json.
void CheckReportCommandLine(const std::vector<std::string>& args,
                            const std::string& format);

}  // namespace ciscal

#endif  // CISCAL_APPS_PIVOT_FLAGS_H_
