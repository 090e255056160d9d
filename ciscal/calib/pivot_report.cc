#include "ciscal/calib/pivot_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include "ciscal/core/error.h"
#include "ciscal/core/json_util.h"
#include "ciscal/core/string_util.h"
#include "ciscal/core/text_reader.h"
#include "ciscal/solvers/estimators/pivot_robust.h"
#include "ciscal/solvers/optim/robust_loss.h"
#include "ciscal/solvers/pivot/pivot_consensus.h"
#include "ciscal/solvers/pivot/pose_quality.h"
#include "ciscal/solvers/pivot/pose_spread.h"
#include "ciscal/solvers/pivot/recording_hygiene.h"

namespace ciscal {
namespace {

std::string Triple(const Vec3& v) {
  return StringPrintf("%10.4f %10.4f %10.4f", v.x(), v.y(), v.z());
}

// The rejected frames as the user knows them: the source's frame ids when
// the input has them (a pose recording), else their numbers.
std::vector<std::string> RejectedIds(const PivotRecording& input,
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

// How the loss scale was chosen, for people.
std::string DescribeScale(const RobustReport& robust) {
  const LossScaleReport& scale = robust.scale;
  switch (scale.source) {
    case LossScaleSource::kNone:
      return "least squares";
    case LossScaleSource::kGiven:
      return StringPrintf("scale %.4g mm (given)", scale.scale_mm);
    case LossScaleSource::kAuto:
      break;
  }
  return StringPrintf(
      "scale %.4g mm (auto: rejects beyond the %g%% radius %.3f mm of the "
      "inlier noise, sigma %.3f mm, dof %.1f; %s after %d refinement%s)",
      scale.scale_mm, 100 * scale.quantile, scale.noise.Radius(scale.quantile),
      scale.noise.sigma_mm, scale.noise.dof,
      scale.settled ? "settled" : "NOT settled", scale.refinements,
      scale.refinements == 1 ? "" : "s");
}

// "55: 420-421, 489-523": the rejected frames by the user's ids when those
// are frame numbers, else by their numbers in the recording (the JSON's
// rejected_frame_ids names them then).
std::string RejectedList(const PivotRecording& input,
                         const PivotEstimate& estimate) {
  std::vector<int> numbers;
  for (const std::string& id : RejectedIds(input, estimate)) {
    uint64_t n = 0;
    if (!ParseUnsignedInteger(id, &n) || n > 1000000000 ||
        (!numbers.empty() && static_cast<int>(n) <= numbers.back())) {
      // The rejected frames are numbered as in the source already.
      return FormatFrameRanges(estimate.rejected_frames) +
             " (frame numbers; rejected_frame_ids in the JSON names them)";
    }
    numbers.push_back(static_cast<int>(n));
  }
  return FormatFrameRanges(numbers);
}

}  // namespace

std::string UsableText(const PivotEstimate& estimate) {
  if (estimate.robust.used &&
      estimate.robust.mean_loss_slope < kMinMeanLossSlope) {
    return StringPrintf(
        "NOT usable: the loss gives the frames %.2g of least squares' weight "
        "at the solution, nothing constrains the fit (the tolerant loss "
        "ignores residuals below its scale; it is not an outlier loss)",
        estimate.robust.mean_loss_slope);
  }
  return estimate.solver.usable ? "usable" : "NOT usable";
}

double PostRadius95(const PivotEstimate& estimate) {
  return Radius95(HeadlinePost(estimate));
}

std::string PivotReportText(const PivotRecording& input,
                            const PivotCalibration& run) {
  const PivotEstimate& estimate = run.estimate;
  const PivotResult& pivot = estimate.pivot;
  std::ostringstream out;
  out << input.label << " from " << PathForMessage(input.source) << "\n";
  out << "method   " << PivotMethodLabel(*run.method, run.options) << ": "
      << DescribePivotMethod(*run.method, run.options) << "\n";
  if (estimate.robust.used) {
    const RobustReport& robust = estimate.robust;
    out << "loss     " << LossTypeToString(robust.loss.type) << ", "
        << DescribeScale(robust)
        << StringPrintf("; inliers %.1f%% of %zu frames",
                        100 * robust.scale.inlier_fraction,
                        pivot.frame_residuals_mm.size());
    if (robust.consensus) {
      out << StringPrintf("; consensus seed %llu, %d samples",
                          static_cast<unsigned long long>(robust.seed),
                          robust.consensus_samples);
    }
    out << "\n";
  }
  const PoseMetricCheck& check = estimate.metric_check;
  if (check.done) {
    out << "model    tool-frame weighting "
        << (check.rejected ? "rejected" : "kept")
        << StringPrintf(
               " (Hausman test at %g: the weighted and isotropic posts lie "
               "%.3f mm apart, T^2 %.1f with %.0f dof, p %.2g)",
               check.level, check.post_difference_mm.norm(), check.statistic,
               check.degrees_of_freedom, check.p_value)
        << (check.rejected ? "; half the difference is added to the "
                             "uncertainty below as model error"
                           : "")
        << "\n";
  }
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
        << StringPrintf(
               "; %.1f effective frames (lag-1 autocorrelation %.2f, "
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
  out << "quality  " << num_frames - rejected << " frames used, rejected "
      << RejectedList(input, estimate)
      << StringPrintf("; rotation spread %.1f deg, translation spread %.1f mm",
                      pivot.rotation_spread_deg,
                      MaxTranslationDistanceMm(estimate.poses))
      << StringPrintf("; %s RMS %.4f mm, max %.4f mm",
                      estimate.residual == PivotResidual::kMarkerDistance
                          ? "marker"
                          : "tip-post",
                      pivot.rms_mm, pivot.max_mm)
      << (estimate.post.valid
              ? StringPrintf("; post 95%% radius %.4f mm",
                             PostRadius95(estimate))
              : std::string("; post 95% radius not available (singular "
                            "covariance)"))
      << StringPrintf("; noise sigma %.4f mm (%s)", estimate.noise_sigma_mm,
                      estimate.noise_estimated ? "estimated" : "given")
      << "\n";
  if (const auto& hygiene = run.hygiene) {
    out << "hygiene  static " << FormatFrameRanges(hygiene->static_frames)
        << "; transit " << FormatFrameRanges(hygiene->transit_frames)
        << StringPrintf(" (motion gate %.3f mm, the noise at the tip)",
                        hygiene->gate_mm)
        << "\n";
  }
  for (const std::string& note : input.notes)
    out << "note     " << note << "\n";
  if (run.method->takes_loss) {
    out << StringPrintf(
        "solver   %d iterations, cost %.6g -> %.6g, %s\n",
        estimate.solver.iterations, estimate.solver.initial_cost,
        estimate.solver.final_cost, UsableText(estimate).c_str());
  }
  if (run.spin) out << SpinReportText(*run.spin);
  return out.str();
}

std::string PivotReportJson(const PivotRecording& input,
                            const PivotCalibration& run,
                            const std::vector<JsonField>& extra) {
  const PivotEstimate& estimate = run.estimate;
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
  const RobustReport& robust = estimate.robust;
  field("loss_scale_mm",
        JsonNumber(robust.used ? robust.loss.scale_mm : refine.loss.scale_mm));
  if (robust.used) {
    field("loss_scale_source",
          JsonString(LossScaleSourceName(robust.scale.source)));
    field("loss_scale_quantile", JsonNumber(robust.scale.quantile));
    field("inlier_noise_sigma_mm", JsonNumber(robust.scale.noise.sigma_mm));
    field("inlier_noise_dof", JsonNumber(robust.scale.noise.dof));
    field("inlier_fraction", JsonNumber(robust.scale.inlier_fraction));
    field("consensus", robust.consensus ? "true" : "false");
    field("seed", std::to_string(robust.seed));
    field("consensus_samples", std::to_string(robust.consensus_samples));
    field("mean_loss_weight", JsonNumber(robust.mean_loss_slope));
  }
  const PoseMetricCheck& check = estimate.metric_check;
  if (check.done) {
    field(
        "metric_check",
        "{\"weighting\": " + JsonString(check.rejected ? "rejected" : "kept") +
            ", \"level\": " + JsonNumber(check.level) +
            ", \"statistic\": " + JsonNumber(check.statistic) +
            ", \"dof\": " + JsonNumber(check.degrees_of_freedom) +
            ", \"p_value\": " + JsonNumber(check.p_value) +
            ", \"post_difference_mm\": " + JsonArray(check.post_difference_mm) +
            ", \"tip_difference_mm\": " + JsonArray(check.tip_difference_mm) +
            "}");
  }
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
  field("lag1_autocorrelation", JsonNumber(honest.within.lag1_autocorrelation));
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
  field("frame_residuals_mm", JsonArray(pivot.frame_residuals_mm));
  field("noise_sigma_mm", JsonNumber(estimate.noise_sigma_mm));
  field("noise_estimated", estimate.noise_estimated ? "true" : "false");
  field("rotation_spread_deg", JsonNumber(pivot.rotation_spread_deg));
  field("translation_spread_mm",
        JsonNumber(MaxTranslationDistanceMm(estimate.poses)));
  field("rejected_frames", JsonArray(estimate.rejected_frames));
  field("rejected_frame_ids", JsonArray(RejectedIds(input, estimate)));
  if (const auto& hygiene = run.hygiene) {
    field("static_frames", JsonArray(hygiene->static_frames));
    field("transit_frames", JsonArray(hygiene->transit_frames));
  }
  std::string notes = "[";
  for (size_t i = 0; i < input.notes.size(); ++i) {
    notes += (i ? ", " : "") + JsonString(input.notes[i]);
  }
  field("notes", notes + "]");
  if (run.spin) {
    const JsonField spin = SpinReportJson(*run.spin);
    field(spin.first, spin.second);
  }
  for (const JsonField& entry : extra) field(entry.first, entry.second);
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
