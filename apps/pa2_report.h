#ifndef CISCAL_APPS_PA2_REPORT_H_
#define CISCAL_APPS_PA2_REPORT_H_

#include <optional>
#include <string>

#include "ciscal/core/pa1_io.h"
#include "ciscal/core/pa2_io.h"
#include "ciscal/pa2/pa2_error_budget.h"
#include "ciscal/pa2/pa2_pipeline.h"

namespace ciscal {

// What a PA2 run is compared with, where the files exist.
struct Pa2References {
  std::optional<Output1> output1;     // <root>-output1.txt
  std::optional<PointCloud> output2;  // <root>-output2.txt
  std::optional<Auxiliary2> truth;    // <root>-auxilliary2.txt
};

// Reads those of <root>-output1.txt, -output2.txt, -auxilliary2.txt that
// exist; throws InputError (file:1) when one holds another number of
// navigation frames than the EM-nav file.
Pa2References ReadPa2References(const Pa2Input& input, const std::string& root);

// The true tips in CT of every navigation frame.
PointCloud TrueTipsInCt(const Auxiliary2& truth);

// e.g. "field degree 5, ridge 1e-09", "identity (none chosen)".
std::string DistortionModelName(const DistortionFit& fit);

// The run's settings, for the report.
struct Pa2Run {
  std::string root;
  size_t num_pivot_frames = 0;  // in the empivot file
  Pa2Options options;
  ErrorBudgetOptions budget;
};

// For people: the distortion model chosen and its residuals, the EM probe,
// the registration's FRE, and per navigation point the tip in CT, its 95%
// radius per error source and the errors against the references.
std::string Pa2ReportText(const Pa2Run& run, const Pa2Result& result,
                          const ErrorBudget& budget,
                          const Pa2References& references);

// The same as one JSON object.
std::string Pa2ReportJson(const Pa2Run& run, const Pa2Result& result,
                          const ErrorBudget& budget,
                          const Pa2References& references);

}  // namespace ciscal

#endif  // CISCAL_APPS_PA2_REPORT_H_
