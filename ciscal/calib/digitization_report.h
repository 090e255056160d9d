#ifndef CISCAL_CALIB_DIGITIZATION_REPORT_H_
#define CISCAL_CALIB_DIGITIZATION_REPORT_H_

#include <string>

#include "ciscal/calib/pivot_recording.h"
#include "ciscal/solvers/digitization/landmark_digitization.h"

namespace ciscal {

// pivot_app --pivots: a landmark-digitizing recording's tip and posts
// (ciscal/solvers/digitization/landmark_digitization.h) for people and as one
// JSON object, frames numbered as in the source. The JSON's "posts" is what
// register_app reads (ciscal/core/point_list_io.h).
std::string DigitizationReportText(const PivotRecording& input,
                                   const DigitizationOptions& options,
                                   const LandmarkDigitization& result);
std::string DigitizationReportJson(const PivotRecording& input,
                                   const DigitizationOptions& options,
                                   const LandmarkDigitization& result);

// RMS of |F_k tip - post| over the frames the fit kept (the --output
// files' Error).
double DigitizationRmsMm(const PivotRecording& input,
                         const LandmarkDigitization& result);

}  // namespace ciscal

#endif  // CISCAL_CALIB_DIGITIZATION_REPORT_H_
