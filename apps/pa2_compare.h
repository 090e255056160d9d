#ifndef CISCAL_APPS_PA2_COMPARE_H_
#define CISCAL_APPS_PA2_COMPARE_H_

#include <string>
#include <vector>

#include "ciscal/pa2/pa2_pipeline.h"

namespace ciscal {

// One PA2 variant of compare_app: the pipeline with one pivot method, loss
// and distortion model.
struct Pa2Variant {
  std::string name;
  Pa2Options options;
};

// The variants compare_app runs on a PA2 set: each of `methods` from the
// registry (those that take a loss with each of `losses`) with the
// distortion model chosen from both directions, and the course's recipe
// (correction model up to degree 5, the closed-form pivot on every frame)
// first.
std::vector<Pa2Variant> Pa2Variants(
    const Pa2Options& base, const std::vector<const PivotMethodInfo*>& methods,
    const std::vector<LossType>& losses);

// Runs every variant on the set at `root` and prints one row each: FRE, the
// distortion model, and output2's worst and RMS error against the expected
// output2 and, when <root>-auxilliary2.txt exists, the true CT positions
// (with the course's own output2 against them last).
void ComparePa2(const std::string& root,
                const std::vector<Pa2Variant>& variants);

}  // namespace ciscal

#endif  // CISCAL_APPS_PA2_COMPARE_H_
