#include "ciscal/solvers/digitization/landmark_digitization.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <algorithm>

#include "ciscal/core/error.h"
#include "ciscal/core/string_util.h"
#include "ciscal/solvers/digitization/multi_pivot_markers.h"
#include "ciscal/solvers/methods/pivot_methods.h"
#include "ciscal/solvers/optim/loss_scale.h"
#include "ciscal/solvers/uncertainty/tool_frame.h"

namespace ciscal {
namespace {

constexpr DigitizationModelInfo kDigitizationModels[] = {
    {DigitizationModel::kPose, "pose", "multi_pivot",
     "robust pose model weighted in the tool frame"},
    {DigitizationModel::kMarkers, "markers", "multi_pivot_markers",
     "robust joint marker model (the tool's marker geometry, every frame's "
     "rotation, the tip and the posts)"},
};

// The post of each episode by the same-post rule (header, step 4).
std::vector<int> SamePosts(const MultiPivotEstimate& per_episode,
                           double quantile, double gate_mm) {
  const double limit = ChiSquareQuantile(quantile, 3);
  const int num_episodes = static_cast<int>(per_episode.posts.size());
  std::vector<int> post_of_episode(num_episodes);
  std::vector<int> first_episode;  // of each post
  const Eigen::MatrixXd& c = per_episode.covariance;
  for (int j = 0; j < num_episodes; ++j) {
    post_of_episode[j] = -1;
    for (size_t post = 0; post < first_episode.size(); ++post) {
      const int a = first_episode[post];
      const Vec3 d = per_episode.posts[j] - per_episode.posts[a];
      const Eigen::Matrix3d cd = c.block<3, 3>(3 + 3 * j, 3 + 3 * j) +
                                 c.block<3, 3>(3 + 3 * a, 3 + 3 * a) -
                                 c.block<3, 3>(3 + 3 * j, 3 + 3 * a) -
                                 c.block<3, 3>(3 + 3 * a, 3 + 3 * j);
      const Eigen::LLT<Eigen::Matrix3d> llt(cd);
      const bool within_noise =
          llt.info() == Eigen::Success && d.dot(llt.solve(d)) <= limit;
      if (d.norm() <= gate_mm || within_noise) {
        post_of_episode[j] = static_cast<int>(post);
        break;
      }
    }
    if (post_of_episode[j] < 0) {
      post_of_episode[j] = static_cast<int>(first_episode.size());
      first_episode.push_back(j);
    }
  }
  return post_of_episode;
}

// The noise of F_k tip - q_e(k) over every frame of the episodes, their
// slips included: the robust estimate ignores those, while the on-frames
// alone are cut at the gate and would shrink it round by round.
NoiseScale TipNoise(const std::vector<Rigid3>& poses,
                    const PivotSegmentation& segmentation,
                    const std::vector<int>& post_of_episode,
                    const MultiPivotEstimate& estimate) {
  std::vector<Vec3> residuals;
  for (size_t j = 0; j < segmentation.episodes.size(); ++j) {
    const PivotEpisode& episode = segmentation.episodes[j];
    for (int k = episode.first_frame; k <= episode.last_frame; ++k) {
      residuals.push_back(poses[k] * estimate.tip -
                          estimate.posts[post_of_episode[j]]);
    }
  }
  return EstimateTipNoise(residuals);
}

std::vector<int> PostOfFrame(const PivotSegmentation& segmentation,
                             const std::vector<int>& post_of_episode,
                             int num_frames) {
  std::vector<int> post_of_frame(num_frames, -1);
  for (size_t j = 0; j < segmentation.episodes.size(); ++j) {
    const PivotEpisode& episode = segmentation.episodes[j];
    for (int k = episode.first_frame; k <= episode.last_frame; ++k) {
      post_of_frame[k] = post_of_episode[j];
    }
  }
  return post_of_frame;
}

}  // namespace

const DigitizationModelInfo& DigitizationModelOf(DigitizationModel model) {
  for (const DigitizationModelInfo& info : kDigitizationModels) {
    if (info.model == model) return info;
  }
  return kDigitizationModels[0];
}

DigitizationModel ParseDigitizationModel(const std::string& name) {
  std::string valid;
  for (const DigitizationModelInfo& info : kDigitizationModels) {
    if (name == info.name) return info.model;
    valid += std::string(valid.empty() ? "" : ", ") + info.name;
  }
  throw InputError("unknown digitization model \"" + name +
                   "\"; valid: " + valid);
}

void DigitizationOptions::Validate() const {
  episodes.Validate();
  solve.Validate();
  if (!(same_post_quantile > 0.0 && same_post_quantile < 1.0)) {
    throw InputError("digitization: same_post_quantile must lie in (0, 1)");
  }
  if (required_posts < 0) {
    throw InputError("digitization: required_posts must be >= 0");
  }
  if (model == DigitizationModel::kMarkers && solve.known_tip) {
    throw InputError(
        "digitization: a known tip goes with the pose model, not the marker "
        "model");
  }
}

LandmarkDigitization DigitizeLandmarks(const std::vector<Rigid3>& poses,
                                       const DigitizationOptions& options,
                                       const std::vector<PointCloud>& frames) {
  options.Validate();
  const bool markers = options.model == DigitizationModel::kMarkers;
  CHECK(!markers || frames.size() == poses.size())
      << "the marker model needs the markers of every pose";
  const int num_frames = static_cast<int>(poses.size());
  LandmarkDigitization result;
  result.seed = SeedPivotTip(poses, options.episodes);
  Vec3 tip = options.solve.known_tip.value_or(result.seed.tip);
  NoiseScale noise = result.seed.noise;
  for (int round = 0; round < 2; ++round) {
    result.segmentation =
        SegmentPivotEpisodes(poses, tip, &noise, options.episodes);
    const int num_episodes =
        static_cast<int>(result.segmentation.episodes.size());
    if (num_episodes == 0) {
      throw InputError("no pivot episode found: no " +
                       std::to_string(options.episodes.WindowFrames()) +
                       " frames in which the tip stayed within " +
                       std::to_string(result.segmentation.gate_mm) +
                       " mm of a point while the tool origin moved " +
                       std::to_string(options.episodes.min_shaft_motion_mm) +
                       " mm");
    }
    std::vector<int> each(num_episodes);
    for (int j = 0; j < num_episodes; ++j) each[j] = j;
    MultiPivotOptions per_episode_options = options.solve;
    const MultiPivotEstimate per_episode = SolveMultiPivot(
        poses, PostOfFrame(result.segmentation, each, num_frames), num_episodes,
        per_episode_options);
    result.post_of_episode = SamePosts(per_episode, options.same_post_quantile,
                                       result.segmentation.gate_mm);
    const int num_posts = 1 + *std::max_element(result.post_of_episode.begin(),
                                                result.post_of_episode.end());
    const std::vector<int> post_of_frame =
        PostOfFrame(result.segmentation, result.post_of_episode, num_frames);
    result.estimate =
        SolveMultiPivot(poses, post_of_frame, num_posts, options.solve);
    tip = result.estimate.tip;
    noise = TipNoise(poses, result.segmentation, result.post_of_episode,
                     result.estimate);
  }
  if (markers) {
    result.estimate = SolveMultiPivotMarkers(
        frames, poses,
        PostOfFrame(result.segmentation, result.post_of_episode, num_frames),
        static_cast<int>(result.estimate.posts.size()), options.solve);
  }
  const int found = static_cast<int>(result.estimate.posts.size());
  if (options.required_posts > 0 && found != options.required_posts) {
    throw InputError("found " + std::to_string(found) + " posts in " +
                     std::to_string(result.segmentation.episodes.size()) +
                     " pivot episodes, but " +
                     std::to_string(options.required_posts) + " were required");
  }
  return result;
}

PivotEstimate CalibrateOneEpisode(const std::vector<Rigid3>& poses,
                                  const std::vector<PointCloud>& frames,
                                  const PivotEpisode& episode,
                                  DigitizationModel model,
                                  const PivotCalibrationOptions& options) {
  const int first = episode.first_frame, end = episode.last_frame + 1;
  const std::vector<Rigid3> on(poses.begin() + first, poses.begin() + end);
  if (model == DigitizationModel::kPose) {
    return EstimatePivotFromPoses(FindPivotMethod("robust_pose"), on, options);
  }
  const std::vector<PointCloud> markers(frames.begin() + first,
                                        frames.begin() + end);
  PivotEstimate estimate =
      EstimatePivot(FindPivotMethod("robust_markers"), markers, options);
  MoveTipToToolFrame(on, markers, &estimate);
  return estimate;
}

}  // namespace ciscal
