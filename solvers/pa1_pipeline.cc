#include "solvers/pa1_pipeline.h"

#include "core/error.h"
#include "solvers/probe_poses.h"

namespace ciscal {
namespace {

void CheckCount(const std::string& what, int expected, int found) {
  if (expected != found) {
    throw InputError("inconsistent data set: " + what + " has " +
                     std::to_string(found) + " markers, the calbody " +
                     std::to_string(expected));
  }
}

}  // namespace

Pa1Input ReadPa1Input(const std::string& file_root) {
  Pa1Input input;
  input.calbody = ReadCalBody(file_root + "-calbody.txt");
  input.calreadings = ReadCalReadings(file_root + "-calreadings.txt");
  input.empivot = ReadEmPivot(file_root + "-empivot.txt");
  input.optpivot = ReadOptPivot(file_root + "-optpivot.txt");
  const CalBody& body = input.calbody;
  const CalFrame& cal = input.calreadings.front();
  CheckCount(file_root + "-calreadings.txt N_D", body.em_base_optical.size(),
             cal.em_base_optical.size());
  CheckCount(file_root + "-calreadings.txt N_A", body.object_optical.size(),
             cal.object_optical.size());
  CheckCount(file_root + "-calreadings.txt N_C", body.object_em.size(),
             cal.object_em.size());
  CheckCount(file_root + "-optpivot.txt N_D", body.em_base_optical.size(),
             input.optpivot.front().em_base_optical.size());
  return input;
}

std::vector<PointCloud> ComputeCExpected(const CalBody& calbody,
                                         const std::vector<CalFrame>& frames,
                                         RegistrationMethod method) {
  std::vector<PointCloud> expected;
  expected.reserve(frames.size());
  for (const CalFrame& frame : frames) {
    const Rigid3 f_d =
        Register(method, calbody.em_base_optical, frame.em_base_optical);
    const Rigid3 f_a =
        Register(method, calbody.object_optical, frame.object_optical);
    expected.push_back(calbody.object_em.Transformed(f_d.inverse() * f_a));
  }
  return expected;
}

std::vector<PointCloud> OpticalProbeInEmBase(
    const CalBody& calbody, const std::vector<OptFrame>& frames,
    RegistrationMethod method) {
  std::vector<PointCloud> in_base;
  in_base.reserve(frames.size());
  for (const OptFrame& frame : frames) {
    const Rigid3 f_d =
        Register(method, calbody.em_base_optical, frame.em_base_optical);
    in_base.push_back(frame.probe_optical.Transformed(f_d.inverse()));
  }
  return in_base;
}

PivotResult CalibrateMarkerPivot(const std::vector<PointCloud>& frames,
                                 RegistrationMethod method,
                                 const PivotOptions& options) {
  return SolvePivotAlgebraic(EstimateProbePoses(frames, method).poses, options);
}

Pa1Result RunPa1(const Pa1Input& input, RegistrationMethod method,
                 const PivotOptions& options) {
  Pa1Result result;
  result.output.c_expected =
      ComputeCExpected(input.calbody, input.calreadings, method);
  result.em_pivot = CalibrateMarkerPivot(input.empivot.frames, method, options);
  result.opt_pivot = CalibrateMarkerPivot(
      OpticalProbeInEmBase(input.calbody, input.optpivot, method), method,
      options);
  result.output.em_post = result.em_pivot.post;
  result.output.opt_post = result.opt_pivot.post;
  return result;
}

}  // namespace ciscal
