#include "ciscal/calib/digitization_report.h"

#include <cmath>
#include <sstream>
#include <vector>

#include "ciscal/core/json_util.h"
#include "ciscal/core/string_util.h"
#include "ciscal/core/text_reader.h"
#include "ciscal/solvers/pivot/recording_hygiene.h"

namespace ciscal {
namespace {

// Why a frame did not enter the fit.
struct UnusedFrames {
  std::vector<int> transit, still, slip, rejected;
};

UnusedFrames Unused(const LandmarkDigitization& result) {
  UnusedFrames unused;
  const std::vector<PivotFrameUse>& use = result.segmentation.use;
  for (size_t k = 0; k < use.size(); ++k) {
    const int frame = static_cast<int>(k);
    if (use[k] == PivotFrameUse::kTransit) unused.transit.push_back(frame);
    if (use[k] == PivotFrameUse::kStill) unused.still.push_back(frame);
    if (use[k] == PivotFrameUse::kSlip &&
        result.estimate.frame_weights[k] < kRejectedWeight) {
      unused.slip.push_back(frame);
    }
    if (use[k] == PivotFrameUse::kEpisode &&
        result.estimate.frame_weights[k] < kRejectedWeight) {
      unused.rejected.push_back(frame);
    }
  }
  return unused;
}

std::string Triple(const Vec3& v) {
  return StringPrintf("%10.4f %10.4f %10.4f", v.x(), v.y(), v.z());
}

std::string Axes(const PointUncertainty& u) {
  return StringPrintf("%.4f %.4f %.4f", u.semi_axes_95_mm.x(),
                      u.semi_axes_95_mm.y(), u.semi_axes_95_mm.z());
}

std::string DescribeMethod(const DigitizationOptions& options,
                           const LandmarkDigitization& result) {
  const PivotEpisodeOptions& e = options.episodes;
  return StringPrintf(
      "multi-pivot: episodes in which the tip stays within %.3f mm of a "
      "point for %g s while the tool origin moves %g mm (%g Hz; gate "
      "max(%g mm, the %g%% radius of the tip's noise)); episodes on one "
      "point (within the gate or by a %g%% test on their joint covariance) "
      "are one post; one tip and all posts jointly, %s, loss %s",
      result.segmentation.gate_mm, e.window_s, e.min_shaft_motion_mm,
      e.frame_rate_hz, e.gate_mm, 100 * e.gate_quantile,
      100 * options.same_post_quantile,
      DigitizationModelOf(options.model).description,
      LossTypeToString(result.estimate.loss.type));
}

}  // namespace

double DigitizationRmsMm(const PivotRecording& input,
                         const LandmarkDigitization& result) {
  const MultiPivotEstimate& estimate = result.estimate;
  double sum = 0.0;
  int count = 0;
  for (size_t j = 0; j < result.segmentation.episodes.size(); ++j) {
    const PivotEpisode& episode = result.segmentation.episodes[j];
    const Vec3& post = estimate.posts[result.post_of_episode[j]];
    for (int k = episode.first_frame; k <= episode.last_frame; ++k) {
      if (estimate.frame_weights[k] < kRejectedWeight) continue;
      sum += (input.poses[k] * estimate.tip - post).squaredNorm();
      ++count;
    }
  }
  return count > 0 ? std::sqrt(sum / count) : 0.0;
}

std::string DigitizationReportText(const PivotRecording& input,
                                   const DigitizationOptions& options,
                                   const LandmarkDigitization& result) {
  const MultiPivotEstimate& estimate = result.estimate;
  const LossScaleReport& scale = estimate.scale;
  std::ostringstream out;
  out << input.label << " from " << PathForMessage(input.source) << "\n";
  out << "method   " << DescribeMethod(options, result) << "\n";
  out << "loss     " << LossTypeToString(estimate.loss.type)
      << StringPrintf(
             ", scale %.4g mm (%s; inlier noise sigma %.3f mm, dof "
             "%.1f); inliers %.1f%% of %d frames in the episodes\n",
             estimate.loss.scale_mm, LossScaleSourceName(scale.source),
             scale.noise.sigma_mm, scale.noise.dof, 100 * scale.inlier_fraction,
             estimate.used_frames);
  const bool given = options.solve.known_tip.has_value();
  out << "tip      " << Triple(estimate.tip) << "  mm (tool frame"
      << (given ? ", given)\n" : " of the recording)\n");
  if (estimate.tip_uncertainty.valid) {
    out << "  sigma  " << Triple(estimate.tip_uncertainty.sigma_mm)
        << "  mm; 95% ellipsoid semi-axes " << Axes(estimate.tip_uncertainty)
        << " mm\n";
  }
  for (size_t p = 0; p < estimate.posts.size(); ++p) {
    std::string episodes;
    for (size_t j = 0; j < result.post_of_episode.size(); ++j) {
      if (result.post_of_episode[j] != static_cast<int>(p)) continue;
      const PivotEpisode& e = result.segmentation.episodes[j];
      const std::vector<int> ends =
          input.SourceFrames({e.first_frame, e.last_frame});
      episodes +=
          StringPrintf("%s%zu (frames %d-%d)", episodes.empty() ? "" : ", ",
                       j + 1, ends[0], ends[1]);
    }
    out << StringPrintf("post %-3zu ", p + 1) << Triple(estimate.posts[p])
        << "  mm (tracker frame); episode"
        << (episodes.find(',') == std::string::npos ? " " : "s ") << episodes
        << "\n";
    out << "  sigma  " << Triple(estimate.post_uncertainty[p].sigma_mm)
        << "  mm; 95% ellipsoid semi-axes "
        << Axes(estimate.post_uncertainty[p]) << " mm\n";
  }
  out << StringPrintf(
      "uncertainty total: correlation-aware within the recording (Newey-West, "
      "bandwidth up to %d frames, lag-1 autocorrelation %.2f) + the "
      "tracker's error field %.2f mm RMS\n",
      estimate.bandwidth_frames, estimate.lag1_autocorrelation,
      estimate.tracker_accuracy_mm);
  const UnusedFrames unused = Unused(result);
  out << "unused   transit "
      << FormatFrameRanges(input.SourceFrames(unused.transit)) << "; still "
      << FormatFrameRanges(input.SourceFrames(unused.still))
      << "; slipped off the point "
      << FormatFrameRanges(input.SourceFrames(unused.slip))
      << "; rejected by the loss "
      << FormatFrameRanges(input.SourceFrames(unused.rejected)) << "\n";
  out << StringPrintf(
      "quality  %zu episodes, %zu posts; tip-post RMS %.4f mm "
      "over the frames kept\n",
      result.segmentation.episodes.size(), estimate.posts.size(),
      DigitizationRmsMm(input, result));
  for (const std::string& note : input.notes)
    out << "note     " << note << "\n";
  return out.str();
}

std::string DigitizationReportJson(const PivotRecording& input,
                                   const DigitizationOptions& options,
                                   const LandmarkDigitization& result) {
  const MultiPivotEstimate& estimate = result.estimate;
  std::ostringstream out;
  out << "{\n";
  const auto field = [&out](const std::string& name, const std::string& value,
                            bool last = false) {
    out << "  " << JsonString(name) << ": " << value << (last ? "\n" : ",\n");
  };
  const auto list = [](const std::vector<std::string>& items) {
    return "[" + Join(items) + "]";
  };
  field("method", JsonString(DigitizationModelOf(options.model).method));
  field("input", JsonString(input.source));
  field("frames", std::to_string(input.poses.size()));
  field("frame_rate_hz", JsonNumber(options.episodes.frame_rate_hz));
  field("gate_mm", JsonNumber(result.segmentation.gate_mm));
  field("loss", JsonString(LossTypeToString(estimate.loss.type)));
  field("loss_scale_mm", JsonNumber(estimate.loss.scale_mm));
  field("loss_scale_source",
        JsonString(LossScaleSourceName(estimate.scale.source)));
  field("inlier_noise_sigma_mm", JsonNumber(estimate.scale.noise.sigma_mm));
  field("inlier_fraction", JsonNumber(estimate.scale.inlier_fraction));
  field("tip", JsonArray(estimate.tip));
  field("tip_given", options.solve.known_tip ? "true" : "false");
  const PointUncertainty& tip = estimate.tip_uncertainty;
  field("tip_sigma_mm", tip.valid ? JsonArray(tip.sigma_mm) : "null");
  field("tip_semi_axes_95_mm",
        tip.valid ? JsonArray(tip.semi_axes_95_mm) : "null");
  std::vector<std::string> posts, sigmas, axes, radii;
  for (size_t p = 0; p < estimate.posts.size(); ++p) {
    posts.push_back(JsonArray(estimate.posts[p]));
    sigmas.push_back(JsonArray(estimate.post_uncertainty[p].sigma_mm));
    axes.push_back(JsonArray(estimate.post_uncertainty[p].semi_axes_95_mm));
    radii.push_back(JsonNumber(Radius95(estimate.post_uncertainty[p])));
  }
  field("posts", list(posts));
  field("post_sigma_mm", list(sigmas));
  field("post_semi_axes_95_mm", list(axes));
  field("post_radius_95_mm", list(radii));
  // The within-recording part alone, per block's diagonal.
  const auto within_sigma = [&estimate](int offset) {
    return JsonArray(Vec3(
        estimate.covariance_within.diagonal().segment<3>(offset).cwiseSqrt()));
  };
  std::vector<std::string> within;
  for (size_t p = 0; p < estimate.posts.size(); ++p) {
    within.push_back(within_sigma(3 + 3 * static_cast<int>(p)));
  }
  field("tip_sigma_mm_within", tip.valid ? within_sigma(0) : "null");
  field("post_sigma_mm_within", list(within));
  field("tracker_accuracy_mm", JsonNumber(estimate.tracker_accuracy_mm));
  field("bandwidth_frames", std::to_string(estimate.bandwidth_frames));
  field("lag1_autocorrelation", JsonNumber(estimate.lag1_autocorrelation));
  std::vector<std::string> episodes;
  for (size_t j = 0; j < result.segmentation.episodes.size(); ++j) {
    const PivotEpisode& e = result.segmentation.episodes[j];
    const std::vector<int> ends =
        input.SourceFrames({e.first_frame, e.last_frame});
    episodes.push_back(StringPrintf(
        "{\"post_index\": %d, \"first_frame\": %d, \"last_frame\": %d, "
        "\"slip_frames\": %s}",
        result.post_of_episode[j], ends[0], ends[1],
        JsonArray(input.SourceFrames(e.slip_frames)).c_str()));
  }
  field("episodes", "[\n    " + Join(episodes, ",\n    ") + "\n  ]");
  const UnusedFrames unused = Unused(result);
  field("unused_frames",
        StringPrintf("{\"transit\": %s, \"still\": %s, \"slip\": %s, "
                     "\"rejected\": %s}",
                     JsonArray(input.SourceFrames(unused.transit)).c_str(),
                     JsonArray(input.SourceFrames(unused.still)).c_str(),
                     JsonArray(input.SourceFrames(unused.slip)).c_str(),
                     JsonArray(input.SourceFrames(unused.rejected)).c_str()));
  field("rms_mm", JsonNumber(DigitizationRmsMm(input, result)));
  std::vector<std::string> notes;
  for (const std::string& note : input.notes) notes.push_back(JsonString(note));
  field("notes", list(notes), /*last=*/true);
  out << "}\n";
  return out.str();
}

}  // namespace ciscal
