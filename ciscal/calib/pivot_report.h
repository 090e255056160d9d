#ifndef CISCAL_CALIB_PIVOT_REPORT_H_
#define CISCAL_CALIB_PIVOT_REPORT_H_

#include <string>
#include <utility>
#include <vector>

#include "ciscal/calib/pivot_calibration.h"
#include "ciscal/calib/pivot_recording.h"

namespace ciscal {

// The calibration for people: tip, post, their uncertainty, and a quality
// report (frames used and rejected, rotation spread, residual RMS and
// maximum, the post's 95% radius, static and transit frames) to tell a good
// recording from a bad one; then the spin calibration, when there is one.
std::string PivotReportText(const PivotRecording& recording,
                            const PivotCalibration& calibration);

// A JSON field a caller adds to the report: its name and its value, already
// JSON (e.g. JsonString(...)).
using JsonField = std::pair<std::string, std::string>;

// The calibration as one JSON object (lengths in mm), with the spin
// calibration and then `extra` after the notes (pivot_live's
// "stopped_because").
std::string PivotReportJson(const PivotRecording& recording,
                            const PivotCalibration& calibration,
                            const std::vector<JsonField>& extra = {});

// "usable", or "NOT usable" with the reason: whether the solver's solution
// can be used.
std::string UsableText(const PivotEstimate& estimate);

// The radius of the post's 95% confidence ellipsoid (its largest semi-axis).
double PostRadius95(const PivotEstimate& estimate);

}  // namespace ciscal

#endif  // CISCAL_CALIB_PIVOT_REPORT_H_
