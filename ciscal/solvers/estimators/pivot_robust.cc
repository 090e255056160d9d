#include "ciscal/solvers/estimators/pivot_robust.h"

#include <algorithm>
#include <cmath>

#include "ciscal/core/error.h"
#include "ciscal/solvers/estimators/pivot_joint.h"
#include "ciscal/solvers/estimators/pivot_pose_refine.h"
#include "ciscal/solvers/optim/loss_slope.h"
#include "ciscal/solvers/pivot/pivot_normal_equations.h"
#include "ciscal/solvers/pivot/probe_poses.h"
#include "ciscal/solvers/uncertainty/pivot_pose_metric.h"
#include "ciscal/solvers/uncertainty/pose_metric_check.h"
#include "ciscal/solvers/uncertainty/tracker_error_model.h"

namespace ciscal {
namespace {

constexpr int kMaxIrlsIterations = 200;

// sqrt(sum_j |G_kj - (R_k (g_j - tip) + post)|^2) per frame: the marker
// model's residual norm of frame k as its loss sees it.
std::vector<double> MarkerResidualNorms(const std::vector<PointCloud>& frames,
                                        const ProbePoses& probe,
                                        const Vec3& tip, const Vec3& post) {
  std::vector<double> norms(frames.size());
  for (size_t k = 0; k < frames.size(); ++k) {
    const Eigen::Matrix3d& rotation = probe.poses[k].linear();
    const Eigen::Matrix3Xd model =
        (rotation * (probe.geometry.points().colwise() - tip)).colwise() + post;
    norms[k] = (frames[k].points() - model).norm();
  }
  return norms;
}

// The M-estimate of the pose model by iteratively reweighted least squares
// from `start`: weights rho'(s_k) / rho'(0) at the current residuals, then
// the weighted least-squares pivot, until the solution stops moving. With a
// `metric` the residuals are S R_k^T e_k, and S is re-estimated from the
// weighted residuals before every solve (feasible GLS, pivot_pose_metric.h).
PivotResult ReweightedPivot(const std::vector<Rigid3>& poses,
                            const PivotResult& start,
                            const LossOptions& loss_options,
                            Eigen::Matrix3d* metric = nullptr,
                            const TrackerErrorModel& tracker = {}) {
  const LossSlope loss(loss_options);
  PivotResult result = start;
  std::vector<double> weights(poses.size());
  std::vector<Vec3> residuals(metric == nullptr ? 0 : poses.size());
  for (int i = 0; i < kMaxIrlsIterations; ++i) {
    Vec3 tip, post;
    if (metric == nullptr) {
      PivotNormalEquations equations;
      for (const Rigid3& pose : poses) {
        equations.Add(
            pose, loss.Weight((pose * result.tip - result.post).squaredNorm()));
      }
      if (!equations.Solve(&tip, &post)) break;
    } else {
      // The tool-frame residuals serve the weights and the metric.
      for (size_t k = 0; k < poses.size(); ++k) {
        residuals[k] = ToolFramePoseResidual(poses[k], result.tip, result.post);
        weights[k] = loss.Weight((*metric * residuals[k]).squaredNorm());
      }
      *metric =
          PoseMetricFromResiduals(residuals, result.tip, weights, tracker);
      PivotMetricNormalEquations equations(*metric);
      for (size_t k = 0; k < poses.size(); ++k) {
        equations.Add(poses[k], weights[k]);
      }
      if (!equations.Solve(&tip, &post)) break;
    }
    const double change =
        (tip - result.tip).norm() + (post - result.post).norm();
    result.tip = tip;
    result.post = post;
    // Ceres polishes the last digits.
    if (change <= 1e-4) break;
  }
  ComputePivotResiduals(poses, &result);
  return result;
}

// |S R_k^T (F_k tip - post)| per frame: the residual norms the pose model's
// loss sees.
std::vector<double> PoseResidualNorms(const PivotEstimate& estimate) {
  if (estimate.pose_metric.isIdentity(0.0)) {
    return estimate.pivot.frame_residuals_mm;
  }
  std::vector<double> norms;
  for (const Rigid3& pose : estimate.poses) {
    norms.push_back(WhitenedPoseResidual(pose, estimate.pivot.tip,
                                         estimate.pivot.post,
                                         estimate.pose_metric)
                        .norm());
  }
  return norms;
}

// Weights, rejected fraction and the scale report's remaining fields;
// `fit_noise` computes the noise of the final fit when the scale was not
// chosen from the data.
template <typename FitNoise>
void FinishReport(const std::vector<double>& residual_norms, double norm_scale,
                  const FitNoise& fit_noise, RobustPivotEstimate* robust) {
  const LossSlope loss(ScaledLossOptions(robust->loss, norm_scale));
  robust->frame_weights.clear();
  double slope_sum = 0.0;
  for (double r : residual_norms) {
    robust->frame_weights.push_back(loss.Weight(r * r));
    double slope;
    loss.Evaluate(r * r, &slope);
    slope_sum += slope;
  }
  robust->mean_loss_slope = slope_sum / residual_norms.size();
  if (robust->mean_loss_slope < kMinMeanLossSlope) {
    robust->estimate.solver.usable = false;
  }
  const int total = static_cast<int>(residual_norms.size());
  robust->scale.inlier_fraction =
      static_cast<double>(total - robust->estimate.rejected_frames.size()) /
      total;
  if (robust->scale.source != LossScaleSource::kAuto) {
    robust->scale.noise = fit_noise();
  }
  robust->seed = robust->consensus.seed;
}

// Stage 2 for either model: `refit` refits with a loss scale and returns the
// noise of its residuals (as the loss sees them) given the previous
// estimate; `to_scale` maps a 95% radius of those residuals to the scale.
template <typename Refit, typename ToScale>
void SettleScale(const RobustPivotOptions& options, NoiseScale noise,
                 const Refit& refit, const ToScale& to_scale,
                 RobustPivotEstimate* robust) {
  LossScaleReport& report = robust->scale;
  report.source = LossScaleSource::kAuto;
  bool settled = false;
  while (report.refinements < options.max_scale_refinements && !settled) {
    const double scale = to_scale(noise.Radius(options.rejection_quantile));
    noise = refit(scale, noise);
    ++report.refinements;
    settled = std::abs(to_scale(noise.Radius(options.rejection_quantile)) -
                       scale) <= options.scale_tolerance * scale;
  }
  report.noise = noise;
  report.scale_mm = to_scale(noise.Radius(options.rejection_quantile));
  report.settled = settled;
  report.quantile = options.rejection_quantile;
  robust->loss.scale_mm = report.scale_mm;
}

void DescribeFixedScale(RobustPivotEstimate* robust) {
  LossScaleReport& report = robust->scale;
  const bool least_squares = robust->loss.type == LossType::kTrivial;
  report.source =
      least_squares ? LossScaleSource::kNone : LossScaleSource::kGiven;
  report.scale_mm = least_squares ? 0.0 : robust->loss.scale_mm;
  report.refinements = 1;
}

// Stage 1: the consensus start, with the recording's rotation spread;
// `robust` may hold a consensus of these poses already (done), and
// `checked_spread_deg` (>= 0) their spread, checked already.
PivotResult ConsensusStart(const std::vector<Rigid3>& poses,
                           const RobustPivotOptions& options,
                           const PivotOptions& pivot,
                           RobustPivotEstimate* robust,
                           double checked_spread_deg) {
  const double spread = checked_spread_deg >= 0.0
                            ? checked_spread_deg
                            : CheckPivotPoses(poses, pivot);
  if (!robust->consensus_used) {
    robust->consensus = PivotConsensus(poses, options.consensus);
  }
  robust->consensus_used = true;
  PivotResult start = robust->consensus.pivot;
  start.rotation_spread_deg = spread;
  return start;
}

bool RejectsFrames(const RobustPivotOptions& options) {
  return RejectionPoint(options.loss.type) > 0.0;
}

// Stage 1: the consensus start for a loss that rejects frames (when asked
// for), else the closed form.
PivotResult Start(const std::vector<Rigid3>& poses,
                  const RobustPivotOptions& options, const PivotOptions& pivot,
                  RobustPivotEstimate* robust,
                  double checked_spread_deg = -1.0) {
  if (RejectsFrames(options) && options.consensus_start) {
    return ConsensusStart(poses, options, pivot, robust, checked_spread_deg);
  }
  return SolvePivotAlgebraic(poses, pivot);
}

RefineOptions RefineWith(const RobustPivotOptions& options,
                         const LossOptions& loss, bool covariance) {
  RefineOptions refine = options.refine;
  refine.loss = loss;
  refine.compute_covariance = covariance && options.refine.compute_covariance;
  return refine;
}

}  // namespace

void RobustPivotOptions::Validate() const {
  // From the data, the given scale is not used.
  if (auto_scale && loss.type == LossType::kTolerant) {
    AutoLossScale(loss.type, 1.0);  // throws, saying why
  } else if (!auto_scale) {
    loss.Validate();
  }
  consensus.Validate();
  ValidateTrackerErrorModel(tracker);
  if (refine.max_iterations < 1) {
    throw InputError("robust pivot: max_iterations must be >= 1");
  }
  if (!(refine.noise_sigma_mm >= 0.0)) {
    throw InputError("robust pivot: noise_sigma_mm must be >= 0 (0: estimate)");
  }
  if (max_scale_refinements < 1) {
    throw InputError("robust pivot: max_scale_refinements must be >= 1");
  }
  if (!(rejection_quantile > 0.0 && rejection_quantile < 1.0)) {
    throw InputError("robust pivot: rejection_quantile must lie in (0, 1)");
  }
  if (!(scale_tolerance > 0.0)) {
    throw InputError("robust pivot: scale_tolerance must be > 0");
  }
  if (!(metric_check_level >= 0.0 && metric_check_level < 1.0)) {
    throw InputError("robust pivot: metric_check_level must lie in [0, 1)");
  }
}

namespace {

// Stages 1-3 on poses, with the metric the options ask for; the consensus
// of `reuse` when it has one (and then its check of the poses). The check's
// isotropic fit (`reuse` given) leaves estimate.poses empty: it is compared
// on `poses`, and the copy is 128 bytes a frame.
RobustPivotEstimate FitPoseModel(const std::vector<Rigid3>& poses,
                                 const RobustPivotOptions& options,
                                 const PivotOptions& pivot,
                                 const RobustPivotEstimate* reuse = nullptr) {
  RobustPivotEstimate robust;
  double checked_spread_deg = -1.0;
  if (reuse != nullptr && reuse->consensus_used) {
    robust.consensus = reuse->consensus;
    robust.consensus_used = true;
    checked_spread_deg = reuse->estimate.pivot.rotation_spread_deg;
  }
  robust.loss = options.loss;
  PivotResult start = Start(poses, options, pivot, &robust, checked_spread_deg);
  Eigen::Matrix3d metric = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d* const metric_or_null =
      options.tool_frame_metric ? &metric : nullptr;
  if (options.tool_frame_metric) {
    std::vector<double> inliers;
    for (bool inlier : robust.consensus.inliers) inliers.push_back(inlier);
    metric = EstimatePoseMetric(poses, start.tip, start.post, inliers,
                                options.tracker);
  }
  // Keeps the start's rotation spread.
  auto reweight = [&](const LossOptions& loss) {
    const double spread_deg = start.rotation_spread_deg;
    start =
        ReweightedPivot(poses, start, loss, metric_or_null, options.tracker);
    start.rotation_spread_deg = spread_deg;
  };
  if (RejectsFrames(options) && options.auto_scale) {
    auto refit = [&](double scale, const NoiseScale& previous) {
      LossOptions loss = options.loss;
      loss.scale_mm = scale;
      reweight(loss);
      return EstimatePoseNoise(poses, start.tip, start.post, &previous, metric);
    };
    auto to_scale = [&](double radius) {
      return AutoLossScale(options.loss.type, radius);
    };
    SettleScale(
        options,
        robust.consensus_used && !options.tool_frame_metric
            ? robust.consensus.noise
            : EstimatePoseNoise(poses, start.tip, start.post, nullptr, metric),
        refit, to_scale, &robust);
  } else {
    DescribeFixedScale(&robust);
    if (options.tool_frame_metric) reweight(robust.loss);
  }
  robust.estimate = RefinePivotPoses(
      poses, start, RefineWith(options, robust.loss, true), metric);
  robust.estimate.pivot.rotation_spread_deg = start.rotation_spread_deg;
  if (reuse == nullptr) robust.estimate.poses = poses;
  const Vec3& tip = robust.estimate.pivot.tip;
  const Vec3& post = robust.estimate.pivot.post;
  FinishReport(
      PoseResidualNorms(robust.estimate), 1.0,
      [&] { return EstimatePoseNoise(poses, tip, post, nullptr, metric); },
      &robust);
  return robust;
}

}  // namespace

RobustPivotEstimate EstimatePivotRobustFromPoses(
    const std::vector<Rigid3>& poses, const RobustPivotOptions& options,
    const PivotOptions& pivot) {
  options.Validate();
  RobustPivotEstimate weighted = FitPoseModel(poses, options, pivot);
  if (!options.tool_frame_metric || options.metric_check_level == 0.0) {
    return weighted;
  }
  // Stage 4: the isotropic fit, against which the weighting is checked.
  // The check needs its solution only.
  RobustPivotOptions without_metric = options;
  without_metric.tool_frame_metric = false;
  without_metric.refine.compute_covariance = false;
  RobustPivotEstimate isotropic;
  try {
    isotropic = FitPoseModel(poses, without_metric, pivot, &weighted);
  } catch (const InputError&) {
    return weighted;  // e.g. tukey leaves it too few frames: no check
  }
  weighted.estimate.metric_check = CheckPoseMetric(
      poses, weighted.estimate, weighted.loss, isotropic.estimate,
      isotropic.loss, options.tracker, options.metric_check_level);
  return weighted;
}

namespace {

RobustPivotEstimate EstimateOnMarkers(const std::vector<PointCloud>& frames,
                                      ProbePoses probe,
                                      const RobustPivotOptions& options,
                                      const PivotOptions& pivot) {
  options.Validate();
  const int n = probe.geometry.size();
  if (n < 3) {
    throw InputError("joint pivot calibration needs at least 3 markers, got " +
                     std::to_string(n));
  }
  // A frame's summed squared marker residuals are sigma^2 chi^2 with 3n
  // degrees of freedom less the 3 of its rotation (its translation is fixed
  // by the pivot) and its share of the 3n + 3 shared parameters.
  const double dof =
      std::max(1.0, 3.0 * n - 3.0 - (3.0 * n + 3.0) / frames.size());
  const double root_n = std::sqrt(static_cast<double>(n));
  RobustPivotEstimate robust;
  robust.loss = options.loss;
  PivotResult start = Start(probe.poses, options, pivot, &robust);
  if (RejectsFrames(options) && options.auto_scale) {
    {
      auto refit = [&](double scale, const NoiseScale& previous) {
        LossOptions loss = options.loss;
        loss.scale_mm = scale;
        const PivotEstimate joint = RefinePivotJoint(
            frames, probe, start, RefineWith(options, loss, false));
        probe = ProbePoses{joint.geometry, joint.poses};
        const double spread_deg = start.rotation_spread_deg;
        start = joint.pivot;
        start.rotation_spread_deg = spread_deg;
        std::vector<double> norms = joint.pivot.frame_residuals_mm;
        for (double& r : norms) r *= root_n;
        return EstimateNoiseScale(norms, dof, previous.sigma_mm);
      };
      // The joint model's loss acts on a frame's RMS marker distance.
      auto to_scale = [&](double radius) {
        return AutoLossScale(options.loss.type, radius / root_n);
      };
      SettleScale(
          options,
          EstimateNoiseScale(
              MarkerResidualNorms(frames, probe, start.tip, start.post), dof),
          refit, to_scale, &robust);
    }
  } else {
    DescribeFixedScale(&robust);
  }
  robust.estimate = RefinePivotJoint(frames, probe, start,
                                     RefineWith(options, robust.loss, true));
  std::vector<double> norms = robust.estimate.pivot.frame_residuals_mm;
  for (double& r : norms) r *= root_n;
  FinishReport(
      norms, root_n, [&] { return EstimateNoiseScale(norms, dof); }, &robust);
  return robust;
}

}  // namespace

RobustPivotEstimate EstimatePivotRobust(const std::vector<PointCloud>& frames,
                                        const RobustPivotOptions& options,
                                        const PivotOptions& pivot,
                                        RegistrationMethod registration) {
  options.Validate();
  return EstimateOnMarkers(frames, EstimateProbePoses(frames, registration),
                           options, pivot);
}

namespace {

RobustPivotOptions FromCalibration(const PivotCalibrationOptions& options,
                                   bool consensus_start) {
  RobustPivotOptions robust;
  robust.loss = options.refine.loss;
  robust.auto_scale = options.robust.auto_scale;
  robust.consensus_start = consensus_start;
  // The registry's Ceres pose model stays the isotropic one.
  robust.tool_frame_metric = consensus_start;
  robust.tracker = options.tracker;
  robust.consensus.seed = options.robust.seed;
  robust.metric_check_level = options.robust.metric_check_level;
  robust.refine = options.refine;
  return robust;
}

PivotEstimate ToEstimate(RobustPivotEstimate robust) {
  PivotEstimate estimate = std::move(robust.estimate);
  RobustReport& report = estimate.robust;
  report.used = true;
  report.loss = robust.loss;
  report.scale = robust.scale;
  report.consensus = robust.consensus_used;
  report.seed = robust.seed;
  report.consensus_samples = robust.consensus.samples;
  report.frame_weights = std::move(robust.frame_weights);
  report.mean_loss_slope = robust.mean_loss_slope;
  return estimate;
}

PivotEstimate RunOnPoses(const PivotData& data,
                         const PivotCalibrationOptions& options,
                         bool consensus_start) {
  return ToEstimate(EstimatePivotRobustFromPoses(
      data.probe.poses, FromCalibration(options, consensus_start),
      options.pivot));
}

PivotEstimate RunOnMarkers(const PivotData& data,
                           const PivotCalibrationOptions& options,
                           bool consensus_start) {
  return ToEstimate(EstimateOnMarkers(data.frames, data.probe,
                                      FromCalibration(options, consensus_start),
                                      options.pivot));
}

}  // namespace

PivotEstimate RunRobustPoseModel(const PivotData& data,
                                 const PivotCalibrationOptions& options) {
  return RunOnPoses(data, options, true);
}

PivotEstimate RunRobustMarkerModel(const PivotData& data,
                                   const PivotCalibrationOptions& options) {
  return RunOnMarkers(data, options, true);
}

PivotEstimate RunPoseModel(const PivotData& data,
                           const PivotCalibrationOptions& options) {
  return RunOnPoses(data, options, false);
}

PivotEstimate RunMarkerModel(const PivotData& data,
                             const PivotCalibrationOptions& options) {
  return RunOnMarkers(data, options, false);
}

}  // namespace ciscal
