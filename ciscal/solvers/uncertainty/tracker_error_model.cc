#include "ciscal/solvers/uncertainty/tracker_error_model.h"

#include <glog/logging.h>

#include <array>
#include <cmath>
#include <map>
#include <random>

#include "ciscal/core/error.h"
#include "ciscal/solvers/optim/loss_slope.h"

namespace ciscal {
namespace {

Eigen::Matrix3d Skew(const Vec3& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

}  // namespace

Eigen::MatrixXd TrackerErrorResponse(const std::vector<Rigid3>& poses,
                                     const PivotEstimate& estimate,
                                     const LossOptions& loss,
                                     const TrackerErrorModel& model,
                                     const TrackerFieldSample* field) {
  ValidateTrackerErrorModel(model);
  if (model.accuracy_mm == 0.0) return Eigen::MatrixXd::Zero(6, 0);
  const int num_frames = static_cast<int>(poses.size());
  const LossSlope rho(loss);
  const Vec3& tip = estimate.pivot.tip;

  // Per frame, how the estimating equations' sum moves with the pose's
  // translation: w A^T W.
  std::vector<Eigen::MatrixXd> response(num_frames);
  std::vector<Vec3> arms(num_frames);
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(6, 6);
  // The weighted pose model's metric in the tracker frame, R_k M R_k^T with
  // M = S^T S (ciscal/solvers/uncertainty/pivot_pose_metric.h).
  const Eigen::Matrix3d information =
      estimate.pose_metric.transpose() * estimate.pose_metric;
  const bool isotropic = estimate.pose_metric.isIdentity(0.0);
  for (int k = 0; k < num_frames; ++k) {
    const Eigen::Matrix3d rotation = poses[k].linear();
    arms[k] = rotation * tip;
    const Vec3 e = arms[k] + poses[k].translation() - estimate.pivot.post;
    const Eigen::Matrix3d weighting =
        isotropic
            ? Eigen::Matrix3d::Identity()
            : Eigen::Matrix3d(rotation * information * rotation.transpose());
    const double w = rho.Weight(e.dot(weighting * e));
    Eigen::Matrix<double, 3, 6> a;
    a << rotation, -Eigen::Matrix3d::Identity();
    response[k] = w * a.transpose() * weighting;
    h += response[k] * a;
  }
  if (field != nullptr) {
    return TrackerFieldResponse(*field, response, arms, h, model);
  }
  return TrackerFieldResponse(poses, response, arms, h, model);
}

TrackerFieldSample SampleTrackerField(const std::vector<Rigid3>& poses,
                                      const TrackerErrorModel& model) {
  ValidateTrackerErrorModel(model);
  TrackerFieldSample field;
  if (model.accuracy_mm == 0.0) return field;
  const int num_frames = static_cast<int>(poses.size());
  const int modes = model.num_modes;
  // Mode m: e(x) = s (a_m cos(f_m . x) + b_m sin(f_m . x)), s =
  // sigma / sqrt(M), sigma = accuracy / sqrt(3) per component; then
  // curl e / 2 = s / 2 f_m x (b_m cos - a_m sin).
  std::mt19937_64 rng(model.seed);
  std::normal_distribution<double> normal(0.0,
                                          1.0 / model.correlation_length_mm);
  field.frequencies.resize(3, modes);
  for (int m = 0; m < modes; ++m) {
    for (int i = 0; i < 3; ++i) field.frequencies(i, m) = normal(rng);
  }
  // Frames whose tool origins share a cell of l / 8 see the same field to
  // within a phase of about 0.1 rad (|f| ~ 1 / l, 0.9 cells from the
  // cell's mean): sum them, so that the cost grows with the volume swept,
  // not with the frames.
  const double cell = model.correlation_length_mm / 8.0;
  std::map<std::array<int64_t, 3>, int> cells;
  field.cell_of.resize(num_frames);
  for (int k = 0; k < num_frames; ++k) {
    const Vec3 c = poses[k].translation() / cell;
    const std::array<int64_t, 3> key = {
        static_cast<int64_t>(std::floor(c.x())),
        static_cast<int64_t>(std::floor(c.y())),
        static_cast<int64_t>(std::floor(c.z()))};
    field.cell_of[k] =
        cells.emplace(key, static_cast<int>(cells.size())).first->second;
  }
  const int num_cells = static_cast<int>(cells.size());
  Eigen::Matrix3Xd origins = Eigen::Matrix3Xd::Zero(3, num_cells);
  Eigen::VectorXd counts = Eigen::VectorXd::Zero(num_cells);
  for (int k = 0; k < num_frames; ++k) {
    origins.col(field.cell_of[k]) += poses[k].translation();
    counts(field.cell_of[k]) += 1.0;
  }
  origins = origins.array().rowwise() / counts.transpose().array();
  // The phases (cells x M) in `sines`, overwritten in place by theirs.
  field.sines = origins.transpose() * field.frequencies;
  field.cosines = field.sines.array().cos().matrix();
  field.sines = field.sines.array().sin().matrix();
  return field;
}

Eigen::MatrixXd TrackerFieldResponse(
    const std::vector<Rigid3>& poses,
    const std::vector<Eigen::MatrixXd>& response, const std::vector<Vec3>& arms,
    const Eigen::MatrixXd& information, const TrackerErrorModel& model) {
  return TrackerFieldResponse(SampleTrackerField(poses, model), response, arms,
                              information, model);
}

Eigen::MatrixXd TrackerFieldResponse(
    const TrackerFieldSample& sample,
    const std::vector<Eigen::MatrixXd>& response, const std::vector<Vec3>& arms,
    const Eigen::MatrixXd& information, const TrackerErrorModel& model) {
  ValidateTrackerErrorModel(model);
  const int p = static_cast<int>(information.rows());
  if (model.accuracy_mm == 0.0) return Eigen::MatrixXd::Zero(p, 0);
  CHECK_EQ(sample.cell_of.size(), response.size());
  const int num_frames = static_cast<int>(response.size());
  const int modes = model.num_modes;
  const std::vector<int>& cell_of = sample.cell_of;
  const Eigen::Matrix3Xd& frequencies = sample.frequencies;
  // Per cell, the summed response to the translation (g) and to the
  // rotation increment (q = g [R t]x) of its frames, as columns of 3p
  // numbers (p x 3, column-major).
  const int num_cells = static_cast<int>(sample.cosines.rows());
  Eigen::MatrixXd g_cells = Eigen::MatrixXd::Zero(3 * p, num_cells);
  Eigen::MatrixXd q_cells = Eigen::MatrixXd::Zero(3 * p, num_cells);
  Eigen::MatrixXd qk(p, 3);
  for (int k = 0; k < num_frames; ++k) {
    qk.noalias() = response[k] * Skew(arms[k]);
    g_cells.col(cell_of[k]) +=
        Eigen::Map<const Eigen::VectorXd>(response[k].data(), 3 * p);
    q_cells.col(cell_of[k]) +=
        Eigen::Map<const Eigen::VectorXd>(qk.data(), 3 * p);
  }
  const Eigen::MatrixXd g_cos = g_cells * sample.cosines;  // 3p x M
  const Eigen::MatrixXd g_sin = g_cells * sample.sines;
  const Eigen::MatrixXd q_cos = q_cells * sample.cosines;
  const Eigen::MatrixXd q_sin = q_cells * sample.sines;

  // d(sum) = sum_k g_k dp_k - q_k dw_k, per unit coefficient; the
  // estimate moves by -s H^-1 d(sum).
  const double s =
      model.accuracy_mm / std::sqrt(3.0 * static_cast<double>(modes));
  const Eigen::MatrixXd h_inverse = information.inverse();
  Eigen::MatrixXd field(p, 6 * modes);
  for (int m = 0; m < modes; ++m) {
    const auto block = [p](const Eigen::MatrixXd& x, int m) {
      return Eigen::Map<const Eigen::MatrixXd>(x.col(m).data(), p, 3);
    };
    const Eigen::Matrix3d f = Skew(frequencies.col(m));
    const Eigen::MatrixXd cos_coefficient =
        block(g_cos, m) + 0.5 * block(q_sin, m) * f;
    const Eigen::MatrixXd sin_coefficient =
        block(g_sin, m) - 0.5 * block(q_cos, m) * f;
    field.middleCols<3>(6 * m) = -s * h_inverse * cos_coefficient;
    field.middleCols<3>(6 * m + 3) = -s * h_inverse * sin_coefficient;
  }
  return field;
}

Eigen::Matrix<double, 6, 6> TrackerErrorCovariance(
    const std::vector<Rigid3>& poses, const PivotEstimate& estimate,
    const LossOptions& loss, const TrackerErrorModel& model) {
  const Eigen::MatrixXd response =
      TrackerErrorResponse(poses, estimate, loss, model);
  return response * response.transpose();
}

CorrelatedPivotUncertainty AddTrackerError(
    const CorrelatedPivotUncertainty& within,
    const Eigen::Matrix<double, 6, 6>& tracker) {
  CorrelatedPivotUncertainty total = within;
  total.covariance = within.covariance + tracker;
  // Satterthwaite per block: block 0 the tip, 3 the post.
  auto grow = [&](int block, bool floor, double dof, double* total_dof,
                  double* quantile) {
    const double within_trace =
        within.covariance.block<3, 3>(block, block).trace();
    const double total_trace =
        total.covariance.block<3, 3>(block, block).trace();
    if (floor || !(within_trace > 0.0)) return;
    const double ratio = total_trace / within_trace;
    *total_dof = dof * ratio * ratio;
    *quantile = Hotelling3Quantile95(*total_dof);
  };
  grow(3, within.model_floor, within.degrees_of_freedom,
       &total.degrees_of_freedom, &total.quantile_95);
  grow(0, within.tip_model_floor, within.tip_degrees_of_freedom,
       &total.tip_degrees_of_freedom, &total.tip_quantile_95);
  RedrawRegions(&total);
  return total;
}

}  // namespace ciscal
