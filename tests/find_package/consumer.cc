#include <cstdio>

#include "ciscal/pa1/pa1_pipeline.h"
#include "ciscal/sim/synthetic.h"
#include "ciscal/solvers/pivot/pivot_algebraic.h"

int main() {
  ciscal::Rng rng(1);
  const ciscal::SyntheticPivot rec =
      ciscal::GeneratePivotRecording(ciscal::PivotScenario{}, &rng);
  const ciscal::PivotResult result = ciscal::SolvePivotAlgebraic(rec.poses);
  const double error = (result.post - rec.post).norm();
  const ciscal::Pa1Dataset data =
      ciscal::GeneratePa1Dataset(ciscal::Pa1Scenario{}, &rng);
  const ciscal::Pa1Result pa1 = ciscal::RunPa1(
      {data.calbody, data.calreadings, data.empivot, data.optpivot});
  const double pa1_error = (pa1.output.em_post - data.truth.em_post).norm();
  std::printf("post error %.3g mm, PA1 EM post error %.3g mm\n", error,
              pa1_error);
  return error < 1e-6 && pa1_error < 1e-6 ? 0 : 1;
}
