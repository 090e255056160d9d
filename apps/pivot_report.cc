#include "apps/pivot_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/string_util.h"
#include "solvers/pose_quality.h"
#include "solvers/robust_loss.h"

namespace ciscal {
namespace {

std::string Triple(const Vec3& v) {
  return StringPrintf("%10.4f %10.4f %10.4f", v.x(), v.y(), v.z());
}

std::string JsonNumber(double value) {
  if (!std::isfinite(value)) return "null";
  return StringPrintf("%.10g", value);
}

std::string JsonArray(const Vec3& v) {
  return "[" + JsonNumber(v.x()) + ", " + JsonNumber(v.y()) + ", " +
         JsonNumber(v.z()) + "]";
}

template <typename Container>
std::string JsonList(const Container& values) {
  std::string out = "[";
  for (size_t i = 0; i < values.size(); ++i) {
    out += (i ? ", " : "") + JsonNumber(values[i]);
  }
  return out + "]";
}

std::string JsonString(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += StringPrintf("\\u%04x", c);
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// The rejected frames as the user knows them: the source's frame ids when
// the input has them (a pose recording), else their numbers.
std::vector<std::string> RejectedIds(const PivotInput& input,
                                     const PivotEstimate& estimate) {
  std::vector<std::string> ids;
  for (int frame : estimate.rejected_frames) {
    const auto at = std::lower_bound(input.frame_numbers.begin(),
                                     input.frame_numbers.end(), frame);
    const size_t k = at - input.frame_numbers.begin();
    ids.push_back(at != input.frame_numbers.end() && *at == frame &&
                          k < input.frame_ids.size()
                      ? input.frame_ids[k]
                      : std::to_string(frame));
  }
  return ids;
}

std::string RejectedList(const std::vector<std::string>& frames) {
  if (frames.empty()) return "none";
  std::string out;
  for (size_t i = 0; i < frames.size(); ++i) out += (i ? " " : "") + frames[i];
  return out;
}

}  // namespace

// The headline uncertainty: the honest (total) one when there is one.
const PointUncertainty& HeadlineTip(const PivotEstimate& estimate) {
  return estimate.honest.valid ? estimate.honest.tip : estimate.tip;
}
const PointUncertainty& HeadlinePost(const PivotEstimate& estimate) {
  return estimate.honest.valid ? estimate.honest.post : estimate.post;
}

double Radius95(const PointUncertainty& u) {
  return u.valid ? u.semi_axes_95_mm.maxCoeff() : NAN;
}

double PostRadius95(const PivotEstimate& estimate) {
  return Radius95(HeadlinePost(estimate));
}

std::string PivotReportText(const PivotInput& input, const PivotRun& run,
                            const PivotEstimate& estimate) {
  const PivotResult& pivot = estimate.pivot;
  std::ostringstream out;
  out << input.label << " from " << input.source << "\n";
  out << "method   " << PivotMethodLabel(*run.method, run.options) << ": "
      << DescribePivotMethod(*run.method, run.options) << "\n";
  out << "post     " << Triple(pivot.post) << "  mm (tracker frame)\n";
  const PointUncertainty& post = HeadlinePost(estimate);
  const HonestUncertainty& honest = estimate.honest;
  if (post.valid) {
    out << "  sigma  " << Triple(post.sigma_mm)
        << "  mm; 95% ellipsoid semi-axes "
        << StringPrintf("%.4f %.4f %.4f mm", post.semi_axes_95_mm.x(),
                  post.semi_axes_95_mm.y(), post.semi_axes_95_mm.z())
        << (honest.valid ? StringPrintf(" (total: within-recording + tracker "
                                  "%.2f mm RMS)",
                                  honest.tracker_accuracy_mm)
                         : std::string())
        << "\n";
  }
  if (honest.valid && estimate.post.valid) {
    out << "  within " << Triple(honest.within.post.sigma_mm)
        << "  mm; independent-noise sigma "
        << StringPrintf("%.4f %.4f %.4f mm", estimate.post.sigma_mm.x(),
                  estimate.post.sigma_mm.y(), estimate.post.sigma_mm.z())
        << StringPrintf("; %.1f effective frames (lag-1 autocorrelation %.2f, "
                  "bandwidth %d)",
                  honest.within.effective_frames,
                  honest.within.lag1_autocorrelation,
                  honest.within.bandwidth_frames)
        << "\n";
  }
  out << "tip      " << Triple(pivot.tip)
      << (input.poses.empty()
              ? "  mm (probe frame: first frame's marker centroid)\n"
              : "  mm (tool frame of the recording)\n");
  if (HeadlineTip(estimate).valid) {
    out << "  sigma  " << Triple(HeadlineTip(estimate).sigma_mm) << "  mm\n";
  }
  if (input.true_post) {
    out << "true post" << Triple(*input.true_post) << "  error "
        << StringPrintf("%.4f mm", (pivot.post - *input.true_post).norm())
        << "\n";
  }
  const int num_frames = static_cast<int>(pivot.frame_residuals_mm.size());
  const int rejected = static_cast<int>(estimate.rejected_frames.size());
  out << "quality  " << num_frames - rejected << " frames used, " << rejected
      << " rejected (" << RejectedList(RejectedIds(input, estimate)) << ")"
      << StringPrintf("; rotation spread %.1f deg, translation spread %.1f mm",
                pivot.rotation_spread_deg,
                MeasurePoseQuality(estimate.poses).translation_spread_mm)
      << StringPrintf("; %s RMS %.4f mm, max %.4f mm",
                estimate.residual == PivotResidual::kMarkerDistance
                    ? "marker"
                    : "tip-post",
                pivot.rms_mm, pivot.max_mm)
      << StringPrintf("; post 95%% radius %.4f mm", PostRadius95(estimate))
      << StringPrintf("; noise sigma %.4f mm (%s)", estimate.noise_sigma_mm,
                estimate.noise_estimated ? "estimated" : "given")
      << "\n";
  for (const std::string& note : input.notes)
    out << "note     " << note << "\n";
  if (run.method->takes_loss) {
    out << StringPrintf("solver   %d iterations, cost %.6g -> %.6g, %s\n",
                        estimate.solver.iterations,
                        estimate.solver.initial_cost,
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
  // The headline (honest: total, correlation-aware) uncertainty, then the
  // within-recording part and the independent-noise one ("_iid").
  const auto uncertainty = [&field](const std::string& suffix,
                                    const PointUncertainty& tip,
                                    const PointUncertainty& post) {
    field("tip_sigma_mm" + suffix,
          tip.valid ? JsonArray(tip.sigma_mm) : "null");
    field("post_sigma_mm" + suffix,
          post.valid ? JsonArray(post.sigma_mm) : "null");
    field("tip_semi_axes_95_mm" + suffix,
          tip.valid ? JsonArray(tip.semi_axes_95_mm) : "null");
    field("post_semi_axes_95_mm" + suffix,
          post.valid ? JsonArray(post.semi_axes_95_mm) : "null");
    field("post_radius_95_mm" + suffix, JsonNumber(Radius95(post)));
  };
  const HonestUncertainty& honest = estimate.honest;
  uncertainty("", HeadlineTip(estimate), HeadlinePost(estimate));
  uncertainty("_within", honest.within.tip, honest.within.post);
  uncertainty("_iid", estimate.tip, estimate.post);
  field("effective_frames", JsonNumber(honest.within.effective_frames));
  field("bandwidth_frames", std::to_string(honest.within.bandwidth_frames));
  field("lag1_autocorrelation",
        JsonNumber(honest.within.lag1_autocorrelation));
  field("quantile_95", JsonNumber(honest.total.quantile_95));
  field("tracker_accuracy_mm", JsonNumber(honest.tracker_accuracy_mm));
  // What rms_mm, max_mm and frame_residuals_mm measure: |F_k tip - post|,
  // or the marker model's RMS marker distance per frame.
  field("residual",
        JsonString(estimate.residual == PivotResidual::kMarkerDistance
                       ? "marker"
                       : "tip_post"));
  field("rms_mm", JsonNumber(pivot.rms_mm));
  field("max_mm", JsonNumber(pivot.max_mm));
  field("frame_residuals_mm", JsonList(pivot.frame_residuals_mm));
  field("noise_sigma_mm", JsonNumber(estimate.noise_sigma_mm));
  field("noise_estimated", estimate.noise_estimated ? "true" : "false");
  field("rotation_spread_deg", JsonNumber(pivot.rotation_spread_deg));
  field("translation_spread_mm",
        JsonNumber(MeasurePoseQuality(estimate.poses).translation_spread_mm));
  field("rejected_frames", JsonList(estimate.rejected_frames));
  std::string ids = "[";
  for (const std::string& id : RejectedIds(input, estimate)) {
    ids += (ids.size() > 1 ? ", " : "") + JsonString(id);
  }
  field("rejected_frame_ids", ids + "]");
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
