#include <cstdio>

#include "core/synthetic.h"
#include "solvers/pivot_algebraic.h"

int main() {
  ciscal::Rng rng(1);
  const ciscal::PivotRecording rec =
      ciscal::GeneratePivotRecording(ciscal::PivotScenario{}, &rng);
  const ciscal::PivotResult result = ciscal::SolvePivotAlgebraic(rec.poses);
  const double error = (result.post - rec.post).norm();
  std::printf("post error %.3g mm\n", error);
  return error < 1e-6 ? 0 : 1;
}
