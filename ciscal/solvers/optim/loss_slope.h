#ifndef CISCAL_SOLVERS_LOSS_SLOPE_H_
#define CISCAL_SOLVERS_LOSS_SLOPE_H_

#include <ceres/loss_function.h>

#include <algorithm>
#include <limits>
#include <memory>

#include "ciscal/solvers/optim/robust_loss.h"

namespace ciscal {

// The derivatives rho'(s) and rho''(s) of MakeLoss(options), as its
// Evaluate gives them, without its value rho(s): what reweighting and the
// sandwich use. For arctan the value is an atan2, most of the time of
// Ceres' Evaluate; its derivatives are closed forms, 1 / (1 + s^2 / a^2)
// (at least the smallest normal double, as in Ceres) and
// -2 s / a^2 / (1 + s^2 / a^2)^2, a = scale^2. Other losses evaluate the
// Ceres loss.
class LossSlope {
 public:
  explicit LossSlope(const LossOptions& options);

  // rho'(s) and, when asked for, rho''(s). Inline: the reweighting calls it
  // for every frame and step.
  void Evaluate(double s, double* slope, double* curvature = nullptr) const {
    if (!arctan_) {
      double rho[3];
      loss_->Evaluate(s, rho);
      *slope = rho[1];
      if (curvature != nullptr) *curvature = rho[2];
      return;
    }
    // As ceres::ArctanLoss::Evaluate computes them.
    const double inv = 1 / (1 + s * s * arctan_b_);
    *slope = std::max(std::numeric_limits<double>::min(), inv);
    if (curvature != nullptr) *curvature = -2.0 * s * arctan_b_ * (inv * inv);
  }

  // RobustWeight(MakeLoss(options).get(), s): rho'(s) / rho'(0).
  double Weight(double s) const {
    double slope;
    Evaluate(s, &slope);
    // x / 1 is x: no division for the losses whose rho'(0) is 1 (all here).
    return slope_at_zero_ == 1.0 ? slope : slope / slope_at_zero_;
  }

 private:
  std::unique_ptr<ceres::LossFunction> loss_;
  bool arctan_ = false;
  double arctan_b_ = 0.0;  // 1 / a^2, as ceres::ArctanLoss keeps it
  double slope_at_zero_ = 1.0;
};

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_LOSS_SLOPE_H_
