#ifndef CISCAL_APPS_PIVOT_REPORT_H_
#define CISCAL_APPS_PIVOT_REPORT_H_

#include <string>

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

// The estimate as one JSON object (lengths in mm).
std::string PivotReportJson(const PivotInput& input, const PivotRun& run,
                            const PivotEstimate& estimate);

// The radius of the post's 95% confidence ellipsoid (its largest semi-axis).
double PostRadius95(const PivotEstimate& estimate);

}  // namespace ciscal

#endif  // CISCAL_APPS_PIVOT_REPORT_H_
