#ifndef CISCAL_APPS_DIGITIZATION_REPORT_H_
#define CISCAL_APPS_DIGITIZATION_REPORT_H_

#include <string>

#include "apps/pivot_input.h"
#include "ciscal/solvers/landmark_digitization.h"

namespace ciscal {

// pivot_app --pivots: a landmark-digitizing recording's tip and posts
// (solvers/landmark_digitization.h) for people and as one JSON object,
// frames numbered as in the source. The JSON's "posts" is what register_app
// reads (core/point_list_io.h).
std::string DigitizationReportText(const PivotInput& input,
                                   const DigitizationOptions& options,
                                   const LandmarkDigitization& result);
std::string DigitizationReportJson(const PivotInput& input,
                                   const DigitizationOptions& options,
                                   const LandmarkDigitization& result);

// RMS of |F_k tip - post| over the frames the fit kept (the --output
// files' Error).
double DigitizationRmsMm(const PivotInput& input,
                         const LandmarkDigitization& result);

}  // namespace ciscal

#endif  // CISCAL_APPS_DIGITIZATION_REPORT_H_
