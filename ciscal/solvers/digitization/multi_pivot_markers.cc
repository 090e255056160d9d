#include "ciscal/solvers/digitization/multi_pivot_markers.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>

#include "ciscal/core/error.h"
#include "ciscal/solvers/digitization/multi_pivot_internal.h"
#include "ciscal/solvers/estimators/pivot_joint.h"
#include "ciscal/solvers/pivot/probe_poses.h"
#include "ciscal/solvers/uncertainty/tool_frame.h"

namespace ciscal {
namespace {

// The used frames, their posts and the start's markers, poses and solution.
struct MarkerProblem {
  std::vector<int> used;
  std::vector<int> post;
  std::vector<PointCloud> frames;
  ProbePoses probe;
  MultiPivotSolution x;
  std::vector<double> squared_norms;  // per used frame
};

std::vector<double> Norms(const std::vector<double>& squared) {
  std::vector<double> norms;
  for (double s : squared) norms.push_back(std::sqrt(s));
  return norms;
}

// Used frame i's terms in theta = (h_1..h_n, q_1..q_P): the single-post
// terms of (h, q_e(i)) placed at q_e(i)'s columns.
FrameTermsFn MarkerTerms(const MarkerProblem& m, const JointPostsFit& fit,
                         const ceres::LossFunction* loss) {
  const int n = fit.geometry.size();
  const int p = 3 * n + 3 * static_cast<int>(fit.posts.size());
  return [&m, &fit, loss, n, p](int i, FrameTerms* terms) {
    FrameTerms local;
    const int e = m.post[i];
    // Frame 0's rotation is the gauge, not a parameter.
    MarkerModelFrameTerms(m.frames[i], fit.poses[i].linear(), fit.geometry,
                          fit.tip, fit.posts[e], loss, i > 0, &local);
    std::vector<int> index(3 * n + 3);
    for (int a = 0; a < 3 * n + 3; ++a) {
      index[a] = a < 3 * n ? a : 3 * n + 3 * e + (a - 3 * n);
    }
    terms->irls = Eigen::MatrixXd::Zero(p, p);
    terms->exact = Eigen::MatrixXd::Zero(p, p);
    terms->score = Eigen::VectorXd::Zero(p);
    for (int a = 0; a < 3 * n + 3; ++a) {
      terms->score(index[a]) = local.score(a);
      for (int b = 0; b < 3 * n + 3; ++b) {
        terms->irls(index[a], index[b]) = local.irls(a, b);
        terms->exact(index[a], index[b]) = local.exact(a, b);
      }
    }
  };
}

}  // namespace

MultiPivotEstimate SolveMultiPivotMarkers(const std::vector<PointCloud>& frames,
                                          const std::vector<Rigid3>& poses,
                                          const std::vector<int>& post_of_frame,
                                          int num_posts,
                                          const MultiPivotOptions& options) {
  options.Validate();
  if (options.known_tip) {
    throw InputError(
        "multi-pivot marker model: a known tip goes with the pose model");
  }
  CHECK_EQ(frames.size(), poses.size());
  CHECK_EQ(post_of_frame.size(), poses.size());
  const MultiPivotEstimate start =
      SolveMultiPivot(poses, post_of_frame, num_posts, options);
  MarkerProblem m;
  for (size_t k = 0; k < poses.size(); ++k) {
    if (post_of_frame[k] < 0) continue;
    m.used.push_back(static_cast<int>(k));
    m.post.push_back(post_of_frame[k]);
    m.frames.push_back(frames[k]);
    m.probe.poses.push_back(poses[k]);
  }
  // The markers in the tool frame of `poses`; InputError on differing
  // counts.
  m.probe.geometry = MarkersInToolFrame(m.probe.poses, m.frames);
  const PointCloud tool_markers = m.probe.geometry;
  const int n = m.probe.geometry.size();
  if (n < 3) {
    throw InputError("multi-pivot marker model needs at least 3 markers, got " +
                     std::to_string(n));
  }
  const int num_used = static_cast<int>(m.used.size());
  m.x.tip = start.tip;
  m.x.posts = start.posts;
  for (int i = 0; i < num_used; ++i) {
    const Rigid3& pose = m.probe.poses[i];
    const Eigen::Matrix3Xd model =
        (pose.linear() * (m.probe.geometry.points().colwise() - m.x.tip))
            .colwise() +
        m.x.posts[m.post[i]];
    m.squared_norms.push_back((m.frames[i].points() - model).squaredNorm());
  }
  // A frame's summed squared residuals: sigma^2 chi^2 with 3n degrees of
  // freedom less its rotation's 3 and its share of the shared parameters.
  const double dof =
      std::max(1.0, 3.0 * n - 3.0 - (3.0 * n + 3.0 * num_posts) / num_used);
  const double root_n = std::sqrt(static_cast<double>(n));
  JointPostsFit fit;
  MultiPivotEstimate out;
  SettleMultiPivotScale(
      options, root_n, EstimateNoiseScale(Norms(m.squared_norms), dof),
      [&](const LossOptions& loss, const NoiseScale* previous) {
        RefineOptions refine;
        refine.loss = loss;
        refine.compute_covariance = false;
        fit = RefineJointPosts(m.frames, m.post, m.probe, m.x.tip, m.x.posts,
                               refine);
        m.probe = ProbePoses{fit.geometry, fit.poses};
        m.x = MultiPivotSolution{fit.tip, fit.posts};
        return EstimateNoiseScale(Norms(fit.squared_norms), dof,
                                  previous ? previous->sigma_mm : 0.0);
      },
      &out);

  out.posts = fit.posts;
  out.used_frames = num_used;
  out.frame_residuals_mm.assign(poses.size(), 0.0);
  out.frame_weights.assign(poses.size(), 0.0);
  const std::unique_ptr<ceres::LossFunction> loss =
      MakeLoss(ScaledLossOptions(out.loss, root_n));
  int kept = 0;
  for (int i = 0; i < num_used; ++i) {
    const int k = m.used[i];
    out.frame_residuals_mm[k] = std::sqrt(fit.squared_norms[i] / n);
    out.frame_weights[k] = RobustWeight(loss.get(), fit.squared_norms[i]);
    if (out.frame_weights[k] < kRejectedWeight) {
      out.rejected_frames.push_back(k);
    } else {
      ++kept;
    }
  }
  out.scale.inlier_fraction = static_cast<double>(kept) / num_used;
  if (kept < 3) {
    throw InputError("multi-pivot marker model: the loss left " +
                     std::to_string(kept) + " frames; it needs 3 or more");
  }

  // To the tool frame of `poses`: tip_tool = t(h), the translation of the
  // registration of h_j = g_j - tip onto the markers there (the tip is
  // h's origin). The covariance is of that, gauge-free: the model's axes
  // are its first frame's, whose own error would otherwise turn the tip.
  const Rigid3 to_tool = ModelToToolFrame(fit.geometry, tool_markers);
  out.tip = to_tool * fit.tip;
  const MultiPivotSolution x{out.tip, fit.posts};
  // The field through the fitted poses in the tool frame (recording-indexed
  // for the problem).
  std::vector<Rigid3> fitted = poses;
  for (int i = 0; i < num_used; ++i) {
    fitted[m.used[i]] = fit.poses[i] * to_tool.inverse();
  }
  MultiPivotProblem problem;
  problem.poses = &fitted;
  problem.frames = m.used;
  problem.post = m.post;
  problem.num_posts = num_posts;
  const int p = 3 * n + 3 * num_posts;
  Eigen::MatrixXd to_blocks = Eigen::MatrixXd::Zero(problem.Size(), p);
  to_blocks.leftCols(3 * n).topRows<3>() =
      TipInToolFrameJacobian(fit.geometry, fit.tip, to_tool.linear());
  to_blocks.rightCols(3 * num_posts).bottomRows(3 * num_posts).setIdentity();
  MultiPivotCovariance(problem, x, p, MarkerTerms(m, fit, loss.get()),
                       to_blocks, Eigen::Matrix3d::Identity(), nullptr,
                       options.covariance, options.tracker, &out);
  return out;
}

}  // namespace ciscal
