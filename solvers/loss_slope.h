#ifndef CISCAL_SOLVERS_LOSS_SLOPE_H_
#define CISCAL_SOLVERS_LOSS_SLOPE_H_

#include <ceres/loss_function.h>

#include <memory>

#include "ciscal/solvers/robust_loss.h"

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

  // rho'(s) and, when asked for, rho''(s).
  void Evaluate(double s, double* slope, double* curvature = nullptr) const;

  // RobustWeight(MakeLoss(options).get(), s): rho'(s) / rho'(0).
  double Weight(double s) const;

 private:
  std::unique_ptr<ceres::LossFunction> loss_;
  bool arctan_ = false;
  double arctan_b_ = 0.0;  // 1 / a^2, as ceres::ArctanLoss keeps it
  double slope_at_zero_ = 1.0;
};

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_LOSS_SLOPE_H_
