#include "solvers/pa1_pipeline.h"

#include "core/error.h"
#include "solvers/probe_poses.h"

namespace ciscal {
namespace {

// `file`'s header count `field` must equal the calbody's.
void CheckCount(const std::string& file, const std::string& field, int expected,
                int found) {
  if (expected != found) {
    throw InputError(file + ":1: inconsistent data set: " + field + " is " +
                     std::to_string(found) + " but the calbody's is " +
                     std::to_string(expected) + "; they must agree");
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
  const std::string calreadings = file_root + "-calreadings.txt";
  CheckCount(calreadings, "N_D", body.em_base_optical.size(),
             cal.em_base_optical.size());
  CheckCount(calreadings, "N_A", body.object_optical.size(),
             cal.object_optical.size());
  CheckCount(calreadings, "N_C", body.object_em.size(), cal.object_em.size());
  CheckCount(file_root + "-optpivot.txt", "N_D", body.em_base_optical.size(),
             input.optpivot.front().em_base_optical.size());
  return input;
}

std::vector<PointCloud> ComputeCExpected(const CalBody& calbody,
                                         const std::vector<CalFrame>& frames,
                                         RegistrationMethod method) {
  std::vector<PointCloud> expected;
  expected.reserve(frames.size());
  for (size_t k = 0; k < frames.size(); ++k) {
    const std::string frame_name = "calibration frame " + std::to_string(k + 1);
    const Rigid3 f_d = WithContext(frame_name + ", F_D (d_i onto D_i)", [&] {
      return Register(method, calbody.em_base_optical,
                      frames[k].em_base_optical);
    });
    const Rigid3 f_a = WithContext(frame_name + ", F_A (a_i onto A_i)", [&] {
      return Register(method, calbody.object_optical, frames[k].object_optical);
    });
    expected.push_back(calbody.object_em.Transformed(f_d.inverse() * f_a));
  }
  return expected;
}

std::vector<PointCloud> OpticalProbeInEmBase(
    const CalBody& calbody, const std::vector<OptFrame>& frames,
    RegistrationMethod method) {
  std::vector<PointCloud> in_base;
  in_base.reserve(frames.size());
  for (size_t k = 0; k < frames.size(); ++k) {
    const Rigid3 f_d = WithContext(
        "optical pivot frame " + std::to_string(k + 1) + ", F_D (d_i onto D_i)",
        [&] {
          return Register(method, calbody.em_base_optical,
                          frames[k].em_base_optical);
        });
    in_base.push_back(frames[k].probe_optical.Transformed(f_d.inverse()));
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
  result.em_pivot = WithContext("EM pivot", [&] {
    return CalibrateMarkerPivot(input.empivot.frames, method, options);
  });
  const std::vector<PointCloud> probe_in_base =
      OpticalProbeInEmBase(input.calbody, input.optpivot, method);
  result.opt_pivot = WithContext("optical pivot", [&] {
    return CalibrateMarkerPivot(probe_in_base, method, options);
  });
  result.output.em_post = result.em_pivot.post;
  result.output.opt_post = result.opt_pivot.post;
  return result;
}

}  // namespace ciscal
