#include "ciscal/solvers/optim/loss_slope.h"

namespace ciscal {

LossSlope::LossSlope(const LossOptions& options) : loss_(MakeLoss(options)) {
  if (options.type == LossType::kArctan) {
    arctan_ = true;
    const double a = options.scale_mm * options.scale_mm;
    arctan_b_ = 1 / (a * a);
  }
  Evaluate(0.0, &slope_at_zero_);
}

}  // namespace ciscal
