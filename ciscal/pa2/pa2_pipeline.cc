#include "ciscal/pa2/pa2_pipeline.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "ciscal/core/error.h"
#include "ciscal/core/pa2_io.h"

namespace ciscal {
namespace {

// `file`'s count `field` must equal the one `other` gives.
void CheckCount(const std::string& file, const std::string& field,
                const std::string& other, int expected, int found) {
  if (expected != found) {
    throw InputError(file + ":1: inconsistent data set: " + field + " is " +
                     std::to_string(found) + " but " + other + " has " +
                     std::to_string(expected) + "; they must agree");
  }
}

// Counts the markers of `frames` outside `box`.
void CountOutside(const Box3& box, const std::vector<PointCloud>& frames,
                  Pa2Result* result) {
  for (const PointCloud& frame : frames) {
    for (int i = 0; i < frame.size(); ++i) {
      const double outside = DistanceOutside(box, frame.point(i));
      result->markers_outside += outside > 0.0;
      result->max_outside_mm = std::max(result->max_outside_mm, outside);
    }
    result->markers_total += frame.size();
  }
}

}  // namespace

Pa2Input ReadPa2Input(const std::string& file_root) {
  Pa2Input input;
  input.pa1 = ReadPa1Input(file_root);
  input.ct_fiducials = ReadCtFiducials(file_root + "-ct-fiducials.txt");
  const std::string fiducials_path = file_root + "-em-fiducialss.txt";
  input.em_fiducials = ReadEmFiducials(fiducials_path);
  const std::string nav_path = file_root + "-EM-nav.txt";
  input.em_nav = ReadEmNav(nav_path);
  const int markers = input.pa1.empivot.frames.front().size();
  const std::string empivot = "the empivot";
  CheckCount(fiducials_path, "N_G", empivot, markers,
             input.em_fiducials.front().size());
  CheckCount(fiducials_path, "N_B", "the ct-fiducials",
             input.ct_fiducials.size(), input.em_fiducials.size());
  CheckCount(nav_path, "N_G", empivot, markers, input.em_nav.front().size());
  return input;
}

DistortionOptions DefaultPa2Distortion() {
  DistortionOptions options;
  options.max_degree = 6;
  options.directions = {DistortionDirection::kCorrection,
                        DistortionDirection::kField};
  return options;
}

Pa2Options CourseRecipeOptions(const Pa2Options& base) {
  Pa2Options course = base;
  course.pivot_method = "algebraic";
  if (!course.distortion) course.distortion = DefaultPa2Distortion();
  course.distortion->max_degree = 5;
  course.distortion->directions = {DistortionDirection::kCorrection};
  course.min_pivot_frames_inside = 1000000;  // every frame
  return course;
}

void Pa2Options::Validate() const {
  calibration.Validate();
  FindPivotMethod(pivot_method);
  if (distortion) distortion->Validate();
  if (min_pivot_frames_inside < calibration.pivot.min_frames) {
    throw InputError(
        "min_pivot_frames_inside must be at least the pivot's "
        "min_frames (" +
        std::to_string(calibration.pivot.min_frames) + "), got " +
        std::to_string(min_pivot_frames_inside));
  }
}

double MaxOutside(const BernsteinDistortion& model, const PointCloud& frame) {
  double outside = 0.0;
  for (int i = 0; i < frame.size(); ++i) {
    outside = std::max(outside, DistanceOutside(model.box, frame.point(i)));
  }
  return outside;
}

std::vector<PointCloud> CorrectFrames(const BernsteinDistortion& model,
                                      const std::vector<PointCloud>& frames) {
  std::vector<PointCloud> corrected;
  corrected.reserve(frames.size());
  for (const PointCloud& frame : frames) {
    corrected.emplace_back(model.Correct(frame.points()));
  }
  return corrected;
}

Vec3 ProbeTipInTracker(const PointCloud& geometry, const Vec3& tip,
                       const PointCloud& markers, RegistrationMethod method) {
  return Register(method, geometry, markers) * tip;
}

Pa2Navigation NavigateWithProbe(const BernsteinDistortion& model,
                                const PivotEstimate& em_pivot,
                                const std::vector<PointCloud>& fiducial_frames,
                                const PointCloud& ct_fiducials,
                                const std::vector<PointCloud>& nav_frames,
                                RegistrationMethod method) {
  Pa2Navigation result;
  result.em_pivot = em_pivot;
  const auto tips = [&](const std::vector<PointCloud>& frames,
                        const std::string& what) {
    const std::vector<PointCloud> corrected = CorrectFrames(model, frames);
    Eigen::Matrix3Xd points(3, corrected.size());
    for (size_t k = 0; k < corrected.size(); ++k) {
      points.col(k) = WithContext(
          what + " " + std::to_string(k + 1) + " (probe onto it)", [&] {
            return ProbeTipInTracker(em_pivot.geometry, em_pivot.pivot.tip,
                                     corrected[k], method);
          });
    }
    return PointCloud(std::move(points));
  };
  result.fiducials_in_em = tips(fiducial_frames, "EM fiducial frame");
  result.em_to_ct = WithContext("F_reg (EM fiducials onto CT fiducials)", [&] {
    return Register(method, result.fiducials_in_em, ct_fiducials);
  });
  result.fre_rms_mm =
      ComparePoints(
          result.fiducials_in_em.Transformed(result.em_to_ct).points(),
          ct_fiducials.points())
          .rms;
  result.tips_in_em = tips(nav_frames, "navigation frame");
  result.tips_in_ct = result.tips_in_em.Transformed(result.em_to_ct);
  return result;
}

Pa2Navigation NavigateInCt(const BernsteinDistortion& model,
                           const std::vector<PointCloud>& pivot_frames,
                           const std::vector<PointCloud>& fiducial_frames,
                           const PointCloud& ct_fiducials,
                           const std::vector<PointCloud>& nav_frames,
                           const Pa2Options& options) {
  const PivotEstimate em_pivot =
      WithContext("EM pivot (distortion-corrected)", [&] {
        return EstimatePivot(FindPivotMethod(options.pivot_method),
                             CorrectFrames(model, pivot_frames),
                             options.calibration);
      });
  return NavigateWithProbe(model, em_pivot, fiducial_frames, ct_fiducials,
                           nav_frames, options.calibration.registration);
}

Pa2Result RunPa2(const Pa2Input& input, const Pa2Options& options) {
  options.Validate();
  const Pa1Input& pa1 = input.pa1;
  Pa2Result result;
  // PA1 on these inputs: C_expected, both posts and, with a correction, the
  // distortion fit (the one PA2 uses throughout).
  const Pa1Result pa1_result =
      RunPa1(pa1, Pa1Options{options.calibration.registration,
                             options.calibration.pivot, options.distortion});
  result.output1 = pa1_result.output;
  result.opt_pivot = pa1_result.opt_pivot;
  if (pa1_result.distortion) result.distortion = pa1_result.distortion->fit;
  const BernsteinDistortion& model = result.distortion.model;
  const std::vector<PointCloud>& pivot_frames = pa1.empivot.frames;
  std::vector<PointCloud> inside_frames;
  for (size_t k = 0; k < pivot_frames.size(); ++k) {
    if (model.NumCoefficients() == 0 ||
        MaxOutside(model, pivot_frames[k]) == 0.0) {
      result.pivot_frames.push_back(static_cast<int>(k));
      inside_frames.push_back(pivot_frames[k]);
    }
  }
  if (static_cast<int>(inside_frames.size()) <
      options.min_pivot_frames_inside) {
    result.pivot_frames.resize(pivot_frames.size());
    std::iota(result.pivot_frames.begin(), result.pivot_frames.end(), 0);
    inside_frames = pivot_frames;
  }
  const std::vector<PointCloud>& inside = inside_frames;
  if (model.NumCoefficients() > 0) {
    for (const std::vector<PointCloud>* frames :
         {&inside, &input.em_fiducials, &input.em_nav}) {
      CountOutside(model.box, *frames, &result);
    }
  }
  result.navigation = NavigateInCt(model, inside, input.em_fiducials,
                                   input.ct_fiducials, input.em_nav, options);
  // output1's EM post is the one the navigation's tip comes with.
  result.output1.em_post = result.navigation.em_pivot.pivot.post;
  return result;
}

}  // namespace ciscal
