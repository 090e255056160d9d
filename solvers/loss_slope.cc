#include "ciscal/solvers/loss_slope.h"

#include <algorithm>
#include <limits>

namespace ciscal {

LossSlope::LossSlope(const LossOptions& options) : loss_(MakeLoss(options)) {
  if (options.type == LossType::kArctan) {
    arctan_ = true;
    const double a = options.scale_mm * options.scale_mm;
    arctan_b_ = 1 / (a * a);
  }
  Evaluate(0.0, &slope_at_zero_);
}

void LossSlope::Evaluate(double s, double* slope, double* curvature) const {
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

double LossSlope::Weight(double s) const {
  double slope;
  Evaluate(s, &slope);
  // x / 1 is x: no division for the losses whose rho'(0) is 1 (all here).
  return slope_at_zero_ == 1.0 ? slope : slope / slope_at_zero_;
}

}  // namespace ciscal
