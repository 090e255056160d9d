#include "solvers/robust_loss.h"

#include <cmath>
#include <cstdio>

#include "core/error.h"

namespace ciscal {
namespace {

std::string JoinedNames() {
  std::string joined;
  for (const std::string& name : ValidLossNames()) {
    joined += (joined.empty() ? "" : ", ") + name;
  }
  return joined;
}

void CheckScale(const std::string& what, double value) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw InputError(what + " must be a positive number of mm, got " +
                     std::to_string(value));
  }
}

}  // namespace

const std::vector<std::string>& ValidLossNames() {
  static const std::vector<std::string> kNames = {
      "trivial", "huber", "softl1", "cauchy", "arctan", "tolerant", "tukey"};
  return kNames;
}

std::unique_ptr<ceres::LossFunction> MakeLoss(const LossOptions& options) {
  const std::string& name = options.name;
  if (name == "trivial") return std::make_unique<ceres::TrivialLoss>();
  const double c = options.scale_mm;
  const bool known = name == "huber" || name == "softl1" || name == "cauchy" ||
                     name == "arctan" || name == "tolerant" || name == "tukey";
  if (!known) {
    throw InputError("unknown loss '" + name +
                     "'; valid losses: " + JoinedNames());
  }
  CheckScale("the " + name + " loss scale", c);
  if (name == "huber") return std::make_unique<ceres::HuberLoss>(c);
  if (name == "softl1") return std::make_unique<ceres::SoftLOneLoss>(c);
  if (name == "cauchy") return std::make_unique<ceres::CauchyLoss>(c);
  if (name == "arctan") return std::make_unique<ceres::ArctanLoss>(c * c);
  if (name == "tukey") return std::make_unique<ceres::TukeyLoss>(c);
  CheckScale("the tolerant loss's second scale", options.scale2_mm);
  return std::make_unique<ceres::TolerantLoss>(
      c * c, options.scale2_mm * options.scale2_mm);
}

LossOptions ScaledLossOptions(const LossOptions& options, double factor) {
  LossOptions scaled = options;
  scaled.scale_mm *= factor;
  scaled.scale2_mm *= factor;
  return scaled;
}

double RobustWeight(const ceres::LossFunction* loss, double squared_norm) {
  if (loss == nullptr) return 1.0;
  double rho[3];
  loss->Evaluate(squared_norm, rho);
  double rho_zero[3];
  loss->Evaluate(0.0, rho_zero);
  return rho[1] / rho_zero[1];
}

void CheckKept(const LossOptions& loss, const std::string& what, int kept,
               int total, int min_kept) {
  if (kept >= min_kept) return;
  char scale[32];
  std::snprintf(scale, sizeof(scale), "%g", loss.scale_mm);
  throw InputError("the " + loss.name + " loss with scale " + scale +
                   " mm rejected " + std::to_string(total - kept) + " of " +
                   std::to_string(total) + " " + what +
                   ", leaving fewer than " + std::to_string(min_kept) +
                   "; the scale is too small for these residuals, choose a "
                   "larger one");
}

}  // namespace ciscal
