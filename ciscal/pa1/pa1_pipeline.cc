#include "ciscal/pa1/pa1_pipeline.h"

#include "ciscal/core/error.h"
#include "ciscal/solvers/pivot/probe_poses.h"

namespace ciscal {
namespace {

// The measured C of every calibration frame (EM tracker coordinates).
std::vector<PointCloud> MeasuredC(const std::vector<CalFrame>& frames) {
  std::vector<PointCloud> measured;
  measured.reserve(frames.size());
  for (const CalFrame& frame : frames) measured.push_back(frame.object_em);
  return measured;
}

EmCorrection CorrectEmPivotWith(const std::vector<CalFrame>& calreadings,
                                const std::vector<PointCloud>& c_expected,
                                const std::vector<PointCloud>& empivot_frames,
                                const DistortionOptions& options) {
  EmCorrection correction;
  correction.fit = FitDistortion(MeasuredC(calreadings), c_expected, options);
  correction.empivot = CorrectDistortion(correction.fit.model, empivot_frames);
  return correction;
}

}  // namespace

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

DistortionFit FitDistortionFromCalibration(const CalBody& calbody,
                                           const std::vector<CalFrame>& frames,
                                           RegistrationMethod method,
                                           const DistortionOptions& options) {
  return FitDistortion(MeasuredC(frames),
                       ComputeCExpected(calbody, frames, method), options);
}

EmCorrection CorrectEmPivot(const CalBody& calbody,
                            const std::vector<CalFrame>& calreadings,
                            const std::vector<PointCloud>& empivot_frames,
                            RegistrationMethod method,
                            const DistortionOptions& options) {
  return CorrectEmPivotWith(calreadings,
                            ComputeCExpected(calbody, calreadings, method),
                            empivot_frames, options);
}

void Pa1Options::Validate() const {
  pivot.Validate();
  if (distortion) distortion->Validate();
}

Pa1Result RunPa1(const Pa1Input& input, const Pa1Options& options) {
  options.Validate();
  const RegistrationMethod method = options.registration;
  Pa1Result result;
  result.output.c_expected =
      ComputeCExpected(input.calbody, input.calreadings, method);
  result.em_pivot = WithContext("EM pivot", [&] {
    return CalibrateMarkerPivot(input.empivot.frames, method, options.pivot);
  });
  const std::vector<PointCloud> probe_in_base =
      OpticalProbeInEmBase(input.calbody, input.optpivot, method);
  result.opt_pivot = WithContext("optical pivot", [&] {
    return CalibrateMarkerPivot(probe_in_base, method, options.pivot);
  });
  result.output.em_post = result.em_pivot.post;
  result.output.opt_post = result.opt_pivot.post;
  if (options.distortion) {
    result.distortion =
        CorrectEmPivotWith(input.calreadings, result.output.c_expected,
                           input.empivot.frames, *options.distortion);
    result.corrected_em_pivot =
        WithContext("distortion-corrected EM pivot", [&] {
          return CalibrateMarkerPivot(result.distortion->empivot.frames, method,
                                      options.pivot);
        });
    result.output.em_post = result.corrected_em_pivot->post;
  }
  return result;
}

}  // namespace ciscal
