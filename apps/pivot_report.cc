#include "apps/pivot_report.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "apps/report_text.h"
#include "solvers/pose_quality.h"
#include "solvers/robust_loss.h"

namespace ciscal {
namespace {

std::string Triple(const Vec3& v) {
  return Printf("%10.4f %10.4f %10.4f", v.x(), v.y(), v.z());
}

std::string RejectedList(const std::vector<int>& frames) {
  if (frames.empty()) return "none";
  std::string out;
  for (size_t i = 0; i < frames.size(); ++i) {
    out += (i ? " " : "") + std::to_string(frames[i]);
  }
  return out;
}

// How far the tool turned and moved, measured on the poses the estimate used.
PoseQuality MeasureMotion(const PivotEstimate& estimate) {
  PoseQualityOptions measure_only;
  measure_only.pivot.min_frames = 0;
  measure_only.pivot.min_rotation_deg = 0.0;
  measure_only.min_translation_mm = 0.0;
  return CheckPoseQuality(estimate.poses, measure_only);
}

}  // namespace

double PostRadius95(const PivotEstimate& estimate) {
  return estimate.post.valid ? estimate.post.semi_axes_95_mm.maxCoeff() : NAN;
}

std::string PivotReportText(const PivotInput& input, const PivotRun& run,
                            const PivotEstimate& estimate) {
  const PivotResult& pivot = estimate.pivot;
  std::ostringstream out;
  out << input.label << " from " << input.source << "\n";
  out << "method   " << PivotMethodLabel(*run.method, run.options) << ": "
      << DescribePivotMethod(*run.method, run.options) << "\n";
  out << "post     " << Triple(pivot.post) << "  mm (tracker frame)\n";
  if (estimate.post.valid) {
    out << "  sigma  " << Triple(estimate.post.sigma_mm)
        << "  mm; 95% ellipsoid semi-axes "
        << Printf("%.4f %.4f %.4f mm", estimate.post.semi_axes_95_mm.x(),
                  estimate.post.semi_axes_95_mm.y(),
                  estimate.post.semi_axes_95_mm.z())
        << "\n";
  }
  out << "tip      " << Triple(pivot.tip)
      << (input.poses.empty()
              ? "  mm (probe frame: first frame's marker centroid)\n"
              : "  mm (tool frame of the recording)\n");
  if (estimate.tip.valid) {
    out << "  sigma  " << Triple(estimate.tip.sigma_mm) << "  mm\n";
  }
  if (input.true_post) {
    out << "true post" << Triple(*input.true_post) << "  error "
        << Printf("%.4f mm", (pivot.post - *input.true_post).norm()) << "\n";
  }
  const int num_frames = static_cast<int>(pivot.frame_residuals_mm.size());
  const int rejected = static_cast<int>(estimate.rejected_frames.size());
  out << "quality  " << num_frames - rejected << " frames used, " << rejected
      << " rejected (" << RejectedList(estimate.rejected_frames) << ")"
      << Printf("; rotation spread %.1f deg, translation spread %.1f mm",
                pivot.rotation_spread_deg,
                MeasureMotion(estimate).translation_spread_mm)
      << Printf("; residual RMS %.4f mm, max %.4f mm", pivot.rms_mm,
                pivot.max_mm)
      << Printf("; post 95%% radius %.4f mm", PostRadius95(estimate))
      << Printf("; noise sigma %.4f mm (%s)", estimate.noise_sigma_mm,
                estimate.noise_estimated ? "estimated" : "given")
      << "\n";
  for (const std::string& note : input.notes)
    out << "note     " << note << "\n";
  if (run.method->takes_loss) {
    out << Printf("solver   %d iterations, cost %.6g -> %.6g, %s\n",
                  estimate.solver.iterations, estimate.solver.initial_cost,
                  estimate.solver.final_cost,
                  estimate.solver.usable ? "usable" : "NOT usable");
  }
  return out.str();
}

std::string PivotReportJson(const PivotInput& input, const PivotRun& run,
                            const PivotEstimate& estimate) {
  const PivotResult& pivot = estimate.pivot;
  std::ostringstream out;
  out << "{\n";
  const auto field = [&out](const std::string& name, const std::string& value,
                            bool last = false) {
    out << "  " << JsonString(name) << ": " << value << (last ? "\n" : ",\n");
  };
  const RefineOptions& refine = run.options.refine;
  field("method", JsonString(PivotMethodLabel(*run.method, run.options)));
  field("model", JsonString(run.method->id));
  field("loss",
        JsonString(run.method->takes_loss ? LossTypeToString(refine.loss.type)
                                          : "trivial"));
  field("loss_scale_mm", JsonNumber(refine.loss.scale_mm));
  field("registration",
        JsonString(RegistrationMethodName(run.options.registration)));
  field("probe", JsonString(input.label));
  field("input", JsonString(input.source));
  field("frames", std::to_string(pivot.frame_residuals_mm.size()));
  field("tip", JsonArray(pivot.tip));
  field("post", JsonArray(pivot.post));
  field("tip_sigma_mm",
        estimate.tip.valid ? JsonArray(estimate.tip.sigma_mm) : "null");
  field("post_sigma_mm",
        estimate.post.valid ? JsonArray(estimate.post.sigma_mm) : "null");
  field("post_semi_axes_95_mm", estimate.post.valid
                                    ? JsonArray(estimate.post.semi_axes_95_mm)
                                    : "null");
  field("post_radius_95_mm", JsonNumber(PostRadius95(estimate)));
  field("rms_mm", JsonNumber(pivot.rms_mm));
  field("max_mm", JsonNumber(pivot.max_mm));
  field("frame_residuals_mm", JsonList(pivot.frame_residuals_mm));
  field("noise_sigma_mm", JsonNumber(estimate.noise_sigma_mm));
  field("noise_estimated", estimate.noise_estimated ? "true" : "false");
  field("rotation_spread_deg", JsonNumber(pivot.rotation_spread_deg));
  field("translation_spread_mm",
        JsonNumber(MeasureMotion(estimate).translation_spread_mm));
  field("rejected_frames", JsonList(estimate.rejected_frames));
  std::string notes = "[";
  for (size_t i = 0; i < input.notes.size(); ++i) {
    notes += (i ? ", " : "") + JsonString(input.notes[i]);
  }
  field("notes", notes + "]");
  if (input.true_post) {
    field("true_post", JsonArray(*input.true_post));
    field("post_error_mm", JsonNumber((pivot.post - *input.true_post).norm()));
  }
  field("iterations", std::to_string(estimate.solver.iterations));
  field("initial_cost", JsonNumber(estimate.solver.initial_cost));
  field("final_cost", JsonNumber(estimate.solver.final_cost));
  field("usable", estimate.solver.usable ? "true" : "false", /*last=*/true);
  out << "}\n";
  return out.str();
}

}  // namespace ciscal
