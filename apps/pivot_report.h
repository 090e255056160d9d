#ifndef CISCAL_APPS_PIVOT_REPORT_H_
#define CISCAL_APPS_PIVOT_REPORT_H_

#include <string>
#include <utility>
#include <vector>

#include "apps/pivot_input.h"
#include "ciscal/solvers/pivot_methods.h"

namespace ciscal {

// What was asked for, printed beside the estimate.
struct PivotRun {
  const PivotMethodInfo* method;
  PivotCalibrationOptions options;
};

// The estimate for people: tip, post, their uncertainty, and a quality
// report (frames used and rejected, rotation spread, residual RMS and
// maximum, the post's 95% radius) to tell a good recording from a bad one.
std::string PivotReportText(const PivotInput& input, const PivotRun& run,
                            const PivotEstimate& estimate);

// A JSON field a caller adds to the report: its name and its value, already
// JSON (e.g. JsonString(...)).
using JsonField = std::pair<std::string, std::string>;

// The estimate as one JSON object (lengths in mm), with `extra` after the
// notes (pivot_live's "stopped_because").
std::string PivotReportJson(const PivotInput& input, const PivotRun& run,
                            const PivotEstimate& estimate,
                            const std::vector<JsonField>& extra = {});

// The command line of a program that prints this report and reads no
// positional argument: throws InputError on an argument, or on a --format
// other than text or json.
void CheckReportCommandLine(const std::vector<std::string>& args,
                            const std::string& format);

// The radius of the post's 95% confidence ellipsoid (its largest semi-axis).
double PostRadius95(const PivotEstimate& estimate);

}  // namespace ciscal

#endif  // CISCAL_APPS_PIVOT_REPORT_H_
