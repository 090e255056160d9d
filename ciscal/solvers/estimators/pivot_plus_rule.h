#ifndef CISCAL_SOLVERS_PIVOT_PLUS_RULE_H_
#define CISCAL_SOLVERS_PIVOT_PLUS_RULE_H_

#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/pivot/pivot_data.h"
#include "ciscal/solvers/pivot/pivot_types.h"

namespace ciscal {

struct PlusRuleResult {
  PivotResult pivot;  // residuals |F_k tip - post| over every frame
  // Frames with at least one dropped equation row, ascending.
  std::vector<int> dropped_frames;
  int dropped_rows = 0;
  int iterations = 0;  // solves after the first
  // Row 3k + axis of the system kept, the kept rows' summed squared
  // residuals (for the noise estimate).
  std::vector<bool> kept_rows;
  double kept_sum_squares = 0.0;
};

// The outlier rule of the PLUS toolkit (what 3D Slicer's pivot calibration
// runs), as a baseline: the algebraic least-squares pivot
//   [R_k  -I] [tip; post] = -p_k   (3 equation rows per frame k),
// then every row whose signed residual r_i (of A x - b) lies 3 sigma or more
// from the mean residual (sigma: their standard deviation, over the kept
// rows) is dropped and the system solved again on the rows kept, until no
// row drops. A frame is out when any of its rows is. Residuals that agree to
// 1e-9 mm drop nothing. Refuses (InputError) what SolvePivotAlgebraic
// refuses, and a rule that left fewer than 6 independent rows.
PlusRuleResult SolvePivotPlusRule(const std::vector<Rigid3>& poses,
                                  const PivotOptions& options = {});

// The registry's entry (ciscal/solvers/methods/pivot_methods.h):
// SolvePivotPlusRule with the first-order covariance sigma^2 (A^T A)^-1 over
// the kept rows, sigma^2 = kept squared residuals / (kept rows - 6) unless
// given.
PivotEstimate PlusRulePivotMethod(const PivotData& data,
                                  const PivotCalibrationOptions& options);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_PIVOT_PLUS_RULE_H_
