#include "ciscal/solvers/estimators/pivot_plus_rule.h"

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "ciscal/core/error.h"
#include "ciscal/solvers/pivot/pivot_algebraic.h"

namespace ciscal {
namespace {

// Three standard deviations from the mean residual, as PLUS.
constexpr double kOutlierSigmas = 3.0;
// Residuals that agree to this (mm) are rounding, not outliers.
constexpr double kMinSigmaMm = 1e-9;

// The rows of [R_k  -I] x = -p_k that `kept` marks.
void KeptSystem(const std::vector<Rigid3>& poses, const std::vector<bool>& kept,
                Eigen::MatrixXd* a, Eigen::VectorXd* b) {
  int rows = 0;
  for (bool k : kept) rows += k;
  a->resize(rows, 6);
  b->resize(rows);
  int row = 0;
  for (size_t i = 0; i < kept.size(); ++i) {
    if (!kept[i]) continue;
    const Rigid3& pose = poses[i / 3];
    const int axis = static_cast<int>(i % 3);
    a->row(row) << pose.linear().row(axis), -Eigen::RowVector3d::Unit(axis);
    (*b)[row] = -pose.translation()[axis];
    ++row;
  }
}

}  // namespace

PlusRuleResult SolvePivotPlusRule(const std::vector<Rigid3>& poses,
                                  const PivotOptions& options) {
  PlusRuleResult result;
  result.pivot = SolvePivotAlgebraic(poses, options);
  std::vector<bool> kept(3 * poses.size(), true);
  Eigen::VectorXd x(6);
  x << result.pivot.tip, result.pivot.post;
  for (;;) {
    Eigen::MatrixXd a;
    Eigen::VectorXd b;
    KeptSystem(poses, kept, &a, &b);
    const Eigen::VectorXd residual = a * x - b;
    const double mean = residual.mean();
    const double sigma =
        std::sqrt((residual.array() - mean).square().sum() / residual.size());
    result.kept_sum_squares = residual.squaredNorm();
    if (sigma <= kMinSigmaMm) break;
    int row = 0;
    int dropped = 0;
    for (size_t i = 0; i < kept.size(); ++i) {
      if (!kept[i]) continue;
      if (std::abs(residual[row] - mean) >= kOutlierSigmas * sigma) {
        kept[i] = false;
        ++dropped;
      }
      ++row;
    }
    if (dropped == 0) break;
    result.dropped_rows += dropped;
    ++result.iterations;
    KeptSystem(poses, kept, &a, &b);
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(
        a, Eigen::ComputeThinU | Eigen::ComputeThinV);
    if (a.rows() < 6 || svd.rank() < 6) {
      throw InputError("PLUS's outlier rule dropped " +
                       std::to_string(result.dropped_rows) + " of " +
                       std::to_string(kept.size()) +
                       " equation rows, leaving the pivot undetermined");
    }
    x = svd.solve(b);
  }
  result.kept_rows = kept;
  result.pivot.tip = x.head<3>();
  result.pivot.post = x.tail<3>();
  ComputePivotResiduals(poses, &result.pivot);
  for (size_t k = 0; k < poses.size(); ++k) {
    if (!kept[3 * k] || !kept[3 * k + 1] || !kept[3 * k + 2]) {
      result.dropped_frames.push_back(static_cast<int>(k));
    }
  }
  return result;
}

PivotEstimate PlusRulePivotMethod(const PivotData& data,
                                  const PivotCalibrationOptions& options) {
  const std::vector<Rigid3>& poses = data.probe.poses;
  const PlusRuleResult plus = SolvePivotPlusRule(poses, options.pivot);
  PivotEstimate estimate;
  estimate.pivot = plus.pivot;
  estimate.rejected_frames = plus.dropped_frames;
  estimate.solver.usable = true;
  Eigen::MatrixXd a;
  Eigen::VectorXd b;
  KeptSystem(poses, plus.kept_rows, &a, &b);
  estimate.noise_estimated = options.refine.noise_sigma_mm <= 0.0;
  const int dof = std::max(1, static_cast<int>(a.rows()) - 6);
  estimate.noise_sigma_mm = estimate.noise_estimated
                                ? std::sqrt(plus.kept_sum_squares / dof)
                                : options.refine.noise_sigma_mm;
  const Eigen::Matrix<double, 6, 6> normal = a.transpose() * a;
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(normal);
  const Eigen::Matrix<double, 6, 6> covariance =
      std::pow(estimate.noise_sigma_mm, 2) *
      ldlt.solve(Eigen::Matrix<double, 6, 6>::Identity());
  if (ldlt.info() == Eigen::Success && covariance.allFinite()) {
    estimate.tip = MakePointUncertainty(covariance.topLeftCorner<3, 3>());
    estimate.post = MakePointUncertainty(covariance.bottomRightCorner<3, 3>());
  }
  return estimate;
}

}  // namespace ciscal
