#include "ciscal/solvers/digitization/multi_pivot.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "ciscal/core/error.h"
#include "ciscal/solvers/digitization/multi_pivot_internal.h"
#include "ciscal/solvers/pivot/pivot_consensus.h"
#include "ciscal/solvers/uncertainty/pivot_pose_metric.h"
#include "ciscal/solvers/uncertainty/tracker_error_model.h"

namespace ciscal {
namespace {

std::vector<double> Weights(const MultiPivotProblem& problem,
                            const MultiPivotSolution& x,
                            const Eigen::Matrix3d& s,
                            const ceres::LossFunction* loss) {
  std::vector<double> weights(problem.frames.size(), 1.0);
  if (loss == nullptr) return weights;
  for (size_t i = 0; i < weights.size(); ++i) {
    weights[i] = RobustWeight(
        loss, problem.Residual(static_cast<int>(i), x, s).squaredNorm());
  }
  return weights;
}

// The weighted least-squares solution for the metric S: the normal
// equations of r_i = S (tip + R_i^T (p_i - q_e)), linear in (tip, q).
// false when they are singular (a post without weight, or rotations that
// do not determine the tip).
bool SolveWeighted(const MultiPivotProblem& problem,
                   const std::vector<double>& weights, const Eigen::Matrix3d& s,
                   MultiPivotSolution* x) {
  const int p = problem.Size();
  const Eigen::Matrix3d m = s.transpose() * s;
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(p, p);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(p);
  for (size_t i = 0; i < problem.frames.size(); ++i) {
    const double w = weights[i];
    if (w == 0.0) continue;
    const Rigid3& pose = problem.Pose(static_cast<int>(i));
    const Eigen::Matrix3d r = pose.linear();
    const int q = problem.PostOffset(problem.post[i]);
    const Eigen::Matrix3d rm = r * m;
    h.block<3, 3>(q, q) += w * rm * r.transpose();
    if (problem.free_tip) {
      h.block<3, 3>(0, 0) += w * m;
      h.block<3, 3>(0, q) -= w * m * r.transpose();
      h.block<3, 3>(q, 0) -= w * rm;
      const Vec3 rtp = r.transpose() * pose.translation();
      rhs.segment<3>(0) -= w * m * rtp;
      rhs.segment<3>(q) += w * rm * rtp;
    } else {
      rhs.segment<3>(q) +=
          w * rm * (x->tip + r.transpose() * pose.translation());
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(h);
  const double largest = eigen.eigenvalues().maxCoeff();
  if (!(largest > 0.0) || eigen.eigenvalues().minCoeff() < 1e-10 * largest) {
    return false;
  }
  const Eigen::VectorXd solution = h.ldlt().solve(rhs);
  if (problem.free_tip) x->tip = solution.segment<3>(0);
  for (int e = 0; e < problem.num_posts; ++e) {
    x->posts[e] = solution.segment<3>(problem.PostOffset(e));
  }
  return true;
}

// The M-estimate for `loss` (nullptr: least squares) from *x by IRLS, the
// metric re-estimated from the weighted residuals before every solve.
void Reweight(const MultiPivotProblem& problem, const ceres::LossFunction* loss,
              bool tool_frame_metric, const TrackerErrorModel& tracker,
              int max_iterations, MultiPivotSolution* x,
              Eigen::Matrix3d* metric) {
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    const std::vector<double> weights = Weights(problem, *x, *metric, loss);
    if (tool_frame_metric) {
      *metric = EstimatePoseMetric(problem.Shifted(*x), x->tip, Vec3::Zero(),
                                   weights, tracker);
    }
    MultiPivotSolution next = *x;
    if (!SolveWeighted(problem, weights, *metric, &next)) {
      throw InputError(
          "multi-pivot: the rotations do not determine the tip and posts "
          "(too little rotation, or the loss left a post without frames)");
    }
    double change = (next.tip - x->tip).norm();
    for (size_t e = 0; e < next.posts.size(); ++e) {
      change = std::max(change, (next.posts[e] - x->posts[e]).norm());
    }
    *x = std::move(next);
    if (change <= 1e-9) break;
  }
}

// c = 1 / (1 - b + b^2 / 3): the fixed-b bias of the demeaned Bartlett
// estimator (pivot_correlated_covariance.h).
double FixedBCorrection(double b) {
  b = std::min(1.0, b);
  return 1.0 / (1.0 - b + b * b / 3.0);
}

// What the tracker's error field adds (tracker_error_model.h): frame i's
// residual R_i tip + p_i - q_e(i) with Jacobian A_i = [R_i | -I at e(i)],
// weighted by w_i R_i S^T S R_i^T.
Eigen::MatrixXd TrackerCovariance(const MultiPivotProblem& problem,
                                  const MultiPivotSolution& x,
                                  const Eigen::Matrix3d& s,
                                  const ceres::LossFunction* loss,
                                  const TrackerErrorModel& tracker) {
  const int p = problem.Size();
  if (tracker.accuracy_mm == 0.0) return Eigen::MatrixXd::Zero(p, p);
  const int num_used = static_cast<int>(problem.frames.size());
  const std::vector<double> weights = Weights(problem, x, s, loss);
  const Eigen::Matrix3d m = s.transpose() * s;
  std::vector<Rigid3> poses;
  std::vector<Eigen::MatrixXd> response;
  std::vector<Vec3> arms;
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(p, p);
  for (int i = 0; i < num_used; ++i) {
    const Rigid3& pose = problem.Pose(i);
    const Eigen::Matrix3d r = pose.linear();
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(3, p);
    if (problem.free_tip) a.leftCols<3>() = r;
    a.middleCols<3>(problem.PostOffset(problem.post[i])) =
        -Eigen::Matrix3d::Identity();
    response.push_back(weights[i] * a.transpose() * (r * m * r.transpose()));
    h += response.back() * a;
    arms.push_back(r * x.tip);
    poses.push_back(pose);
  }
  const Eigen::MatrixXd field =
      TrackerFieldResponse(poses, response, arms, h, tracker);
  return field * field.transpose();
}

// Used frame i's terms of the pose model: e_i = S R_i^T (F_i tip - q_e(i)),
// J_i nonzero in the tip's block and its post's.
FrameTermsFn PoseModelTerms(const MultiPivotProblem& problem,
                            const MultiPivotSolution& x,
                            const Eigen::Matrix3d& s,
                            const ceres::LossFunction* loss) {
  return [&problem, &x, &s, loss](int i, FrameTerms* terms) {
    const int p = problem.Size();
    Eigen::MatrixXd j = Eigen::MatrixXd::Zero(3, p);
    if (problem.free_tip) j.leftCols<3>() = s;
    j.middleCols<3>(problem.PostOffset(problem.post[i])) =
        -s * problem.Pose(i).linear().transpose();
    const Vec3 e = problem.Residual(i, x, s);
    double rho[3] = {0.0, 1.0, 0.0};
    if (loss != nullptr) loss->Evaluate(e.squaredNorm(), rho);
    const Eigen::VectorXd g = j.transpose() * e;
    terms->irls = rho[1] * j.transpose() * j;
    terms->exact = terms->irls + 2.0 * rho[2] * g * g.transpose();
    terms->score = rho[1] * g;
  };
}

}  // namespace

// The sandwich with a long-run middle, per block as the header says.
void MultiPivotCovariance(
    const MultiPivotProblem& problem, const MultiPivotSolution& x, int p,
    const FrameTermsFn& frame_terms, const Eigen::MatrixXd& to_blocks,
    const Eigen::Matrix3d& field_metric, const ceres::LossFunction* field_loss,
    const CorrelatedCovarianceOptions& options,
    const TrackerErrorModel& tracker, MultiPivotEstimate* out) {
  const int num_used = static_cast<int>(problem.frames.size());
  const bool transform_blocks = to_blocks.size() > 0;
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(p, p);
  Eigen::MatrixXd h_irls = Eigen::MatrixXd::Zero(p, p);
  Eigen::MatrixXd scores(p, num_used);
  FrameTerms terms;
  for (int i = 0; i < num_used; ++i) {
    frame_terms(i, &terms);
    h_irls += terms.irls;
    h += terms.exact;
    scores.col(i) = terms.score;
  }
  // Many frames on a redescending loss's falling side make the exact
  // Hessian indefinite; the IRLS one is then used.
  if (Eigen::LLT<Eigen::MatrixXd>(h).info() != Eigen::Success) h = h_irls;
  Eigen::MatrixXd h_inverse = h.inverse();
  Eigen::MatrixXd spread = Eigen::MatrixXd::Zero(p, p);
  for (int i = 0; i < num_used; ++i) {
    frame_terms(i, &terms);
    spread += terms.exact * h_inverse * terms.exact;
  }
  Eigen::MatrixXd shortfall = h_inverse * spread * h_inverse;
  Eigen::MatrixXd influence = h_inverse * scores;
  if (transform_blocks) {  // to the blocks [tip; q_1..q_P]
    shortfall = to_blocks * shortfall * to_blocks.transpose();
    h_inverse = to_blocks * h_inverse * to_blocks.transpose();
    influence = to_blocks * influence;
  }
  const LongRunCovariance lrc = EstimateLongRunCovariance(
      influence, shortfall.trace() / h_inverse.trace(), {}, options);
  const double m = lrc.bandwidth + 1.0;
  const double joint_correction =
      FixedBCorrection(m * shortfall.trace() / h_inverse.trace());
  // Per block: its own leverage's correction, frames and quantile; and the
  // longer of the joint bandwidth and its own, as the tip's block for one
  // post (pivot_correlated_covariance.cc): orientation error, through the
  // tip's lever, correlates the influence far longer than the pooled lag-1
  // autocorrelation shows.
  const int num_blocks = static_cast<int>(influence.rows()) / 3;
  Eigen::VectorXd scale(3 * num_blocks);
  std::vector<double> dof(num_blocks);
  std::vector<int> bandwidth(num_blocks, lrc.bandwidth);
  std::vector<Eigen::Matrix3d> own_blocks(num_blocks);
  for (int b = 0; b < num_blocks; ++b) {
    const double leverage = shortfall.block<3, 3>(3 * b, 3 * b).trace() /
                            h_inverse.block<3, 3>(3 * b, 3 * b).trace();
    scale.segment<3>(3 * b).setConstant(
        std::sqrt(FixedBCorrection(m * leverage) / joint_correction));
    const Eigen::MatrixXd rows = influence.middleRows<3>(3 * b);
    int longest = lrc.bandwidth;
    for (int a = 0; a < 3; ++a) {
      longest = std::max(
          longest,
          EstimateLongRunCovariance(rows, leverage, {a}, options).bandwidth);
    }
    if (longest > lrc.bandwidth) {
      CorrelatedCovarianceOptions fixed = options;
      fixed.bandwidth = longest;
      bandwidth[b] = longest;
      own_blocks[b] =
          EstimateLongRunCovariance(rows, leverage, {}, fixed).covariance;
    }
    const bool tip_block = problem.free_tip && b == 0;
    int frames = 0;
    for (int i = 0; i < num_used; ++i) {
      const bool in_block =
          tip_block || problem.PostOffset(problem.post[i]) == 3 * b;
      frames +=
          in_block && out->frame_weights[problem.frames[i]] >= kRejectedWeight;
    }
    dof[b] = std::max(
        3.0, std::min(frames - 2.0, 1.5 * frames / (bandwidth[b] + 1.0)));
  }
  // A block-diagonal congruence T C T^T, so that the whole stays positive
  // semi-definite (the same-post rule uses its cross blocks): a scale for
  // the blocks that keep the joint bandwidth, own^1/2 joint^-1/2 for those
  // that take their own.
  Eigen::MatrixXd transform = scale.asDiagonal();
  for (int b = 0; b < num_blocks; ++b) {
    if (bandwidth[b] == lrc.bandwidth) continue;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> own(own_blocks[b]);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> joint(
        lrc.covariance.block<3, 3>(3 * b, 3 * b));
    if (joint.eigenvalues().minCoeff() <= 0.0) continue;
    transform.block<3, 3>(3 * b, 3 * b) =
        own.operatorSqrt() * joint.operatorInverseSqrt();
  }
  Eigen::MatrixXd covariance =
      transform * lrc.covariance * transform.transpose();
  out->bandwidth_frames = *std::max_element(bandwidth.begin(), bandwidth.end());
  out->lag1_autocorrelation = lrc.lag1_autocorrelation;
  const int offset = problem.free_tip ? 3 : 0;
  out->tracker_accuracy_mm = tracker.accuracy_mm;
  const Eigen::MatrixXd field =
      TrackerCovariance(problem, x, field_metric, field_loss, tracker);
  // Satterthwaite per block, as AddTrackerError: the field is a model, not
  // an estimate, so the degrees of freedom grow with its share.
  for (int b = 0; b < num_blocks; ++b) {
    const double within = covariance.block<3, 3>(3 * b, 3 * b).trace();
    const double total = within + field.block<3, 3>(3 * b, 3 * b).trace();
    if (within > 0.0) dof[b] *= (total / within) * (total / within);
  }
  out->covariance = Eigen::MatrixXd::Zero(3 + 3 * problem.num_posts,
                                          3 + 3 * problem.num_posts);
  out->covariance_within = out->covariance;
  const int size = 3 * num_blocks;
  out->covariance_within.bottomRightCorner(size, size) = covariance;
  covariance += field;
  out->covariance.bottomRightCorner(size, size) = covariance;
  if (problem.free_tip) {
    out->tip_degrees_of_freedom = dof[0];
    out->tip_uncertainty = MakePointUncertaintyAt(
        covariance.topLeftCorner<3, 3>(), Hotelling3Quantile95(dof[0]));
  }
  for (int e = 0; e < problem.num_posts; ++e) {
    const double nu = dof[(offset + 3 * e) / 3];
    out->post_degrees_of_freedom.push_back(nu);
    out->post_uncertainty.push_back(MakePointUncertaintyAt(
        covariance.block<3, 3>(offset + 3 * e, offset + 3 * e),
        Hotelling3Quantile95(nu)));
  }
}

void MultiPivotOptions::Validate() const {
  if (auto_scale && loss.type == LossType::kTolerant) {
    AutoLossScale(loss.type, 1.0);  // throws, saying why
  } else if (!auto_scale) {
    loss.Validate();
  }
  if (!(rejection_quantile > 0.0 && rejection_quantile < 1.0)) {
    throw InputError("multi-pivot: rejection_quantile must lie in (0, 1)");
  }
  if (max_scale_refinements < 1 || max_iterations < 1) {
    throw InputError("multi-pivot: iteration limits must be >= 1");
  }
  if (!(scale_tolerance > 0.0)) {
    throw InputError("multi-pivot: scale_tolerance must be > 0");
  }
  if (known_tip && !known_tip->allFinite()) {
    throw InputError("multi-pivot: the known tip must be finite");
  }
  ValidateTrackerErrorModel(tracker);
}

bool ChoosesScale(const MultiPivotOptions& options) {
  return RejectionPoint(options.loss.type) > 0.0 && options.auto_scale;
}

void SettleMultiPivotScale(const MultiPivotOptions& options,
                           double norm_per_scale, NoiseScale noise,
                           const MultiPivotRefit& refit,
                           MultiPivotEstimate* out) {
  out->loss = options.loss;
  LossScaleReport& report = out->scale;
  if (ChoosesScale(options)) {
    report.source = LossScaleSource::kAuto;
    report.settled = false;
    const auto to_scale = [&](const NoiseScale& n) {
      return AutoLossScale(
          options.loss.type,
          n.Radius(options.rejection_quantile) / norm_per_scale);
    };
    while (report.refinements < options.max_scale_refinements &&
           !report.settled) {
      out->loss.scale_mm = to_scale(noise);
      noise = refit(out->loss, &noise);
      ++report.refinements;
      report.settled = std::abs(to_scale(noise) - out->loss.scale_mm) <=
                       options.scale_tolerance * out->loss.scale_mm;
    }
    report.noise = noise;
    report.quantile = options.rejection_quantile;
  } else {
    report.source = options.loss.type == LossType::kTrivial
                        ? LossScaleSource::kNone
                        : LossScaleSource::kGiven;
    report.refinements = 1;
    report.noise = refit(out->loss, nullptr);
  }
  report.scale_mm =
      options.loss.type == LossType::kTrivial ? 0.0 : out->loss.scale_mm;
}

MultiPivotEstimate SolveMultiPivot(const std::vector<Rigid3>& poses,
                                   const std::vector<int>& post_of_frame,
                                   int num_posts,
                                   const MultiPivotOptions& options) {
  options.Validate();
  CHECK_EQ(poses.size(), post_of_frame.size());
  CHECK_GE(num_posts, 1);
  MultiPivotProblem problem;
  problem.poses = &poses;
  problem.num_posts = num_posts;
  problem.free_tip = !options.known_tip.has_value();
  std::vector<int> counts(num_posts, 0);
  for (size_t k = 0; k < poses.size(); ++k) {
    const int e = post_of_frame[k];
    if (e < 0) continue;
    CHECK_LT(e, num_posts);
    problem.frames.push_back(static_cast<int>(k));
    problem.post.push_back(e);
    ++counts[e];
  }
  for (int e = 0; e < num_posts; ++e) {
    if (counts[e] < 3) {
      throw InputError("multi-pivot: post " + std::to_string(e + 1) + " has " +
                       std::to_string(counts[e]) +
                       " frames; it needs 3 or more");
    }
  }
  MultiPivotSolution x;
  x.tip = options.known_tip.value_or(Vec3::Zero());
  x.posts.assign(num_posts, Vec3::Zero());
  Eigen::Matrix3d metric = Eigen::Matrix3d::Identity();
  MultiPivotEstimate out;
  out.loss = options.loss;
  // The least-squares start, isotropic.
  Reweight(problem, nullptr, false, options.tracker, 1, &x, &metric);
  NoiseScale noise;
  if (ChoosesScale(options)) {
    Reweight(problem, nullptr, options.tool_frame_metric, options.tracker,
             options.max_iterations, &x, &metric);
    noise = EstimatePoseNoise(problem.Shifted(x), x.tip, Vec3::Zero(), nullptr,
                              metric);
  }
  SettleMultiPivotScale(
      options, 1.0, noise,
      [&](const LossOptions& loss, const NoiseScale* previous) {
        Reweight(problem, MakeLoss(loss).get(), options.tool_frame_metric,
                 options.tracker, options.max_iterations, &x, &metric);
        return EstimatePoseNoise(problem.Shifted(x), x.tip, Vec3::Zero(),
                                 previous, metric);
      },
      &out);

  out.tip = x.tip;
  out.posts = x.posts;
  out.metric = metric;
  out.used_frames = static_cast<int>(problem.frames.size());
  out.frame_residuals_mm.assign(poses.size(), 0.0);
  out.frame_weights.assign(poses.size(), 0.0);
  const std::unique_ptr<ceres::LossFunction> loss = MakeLoss(out.loss);
  const std::vector<double> weights = Weights(problem, x, metric, loss.get());
  int kept = 0;
  for (size_t i = 0; i < problem.frames.size(); ++i) {
    const int k = problem.frames[i];
    out.frame_residuals_mm[k] =
        problem.Residual(static_cast<int>(i), x, metric).norm();
    out.frame_weights[k] = weights[i];
    if (weights[i] < kRejectedWeight) {
      out.rejected_frames.push_back(k);
    } else {
      ++kept;
    }
  }
  out.scale.inlier_fraction = static_cast<double>(kept) / out.used_frames;
  MultiPivotCovariance(problem, x, problem.Size(),
                       PoseModelTerms(problem, x, metric, loss.get()),
                       Eigen::MatrixXd(), metric, loss.get(),
                       options.covariance, options.tracker, &out);
  return out;
}

}  // namespace ciscal
