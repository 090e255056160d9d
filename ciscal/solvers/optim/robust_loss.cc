#include "ciscal/solvers/optim/robust_loss.h"

#include <glog/logging.h>

#include <cmath>
#include <cstdio>

#include "ciscal/core/error.h"
#include "ciscal/core/string_util.h"

namespace ciscal {
namespace {

// The one table of losses: the enum, its name.
struct LossEntry {
  LossType type;
  const char* name;
};
constexpr LossEntry kLosses[] = {
    {LossType::kTrivial, "trivial"}, {LossType::kHuber, "huber"},
    {LossType::kSoftLOne, "softl1"}, {LossType::kCauchy, "cauchy"},
    {LossType::kArctan, "arctan"},   {LossType::kTolerant, "tolerant"},
    {LossType::kTukey, "tukey"},
};

void CheckScale(const std::string& what, double value) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw InputError(what + " must be a positive number of mm, got " +
                     std::to_string(value));
  }
}

}  // namespace

const std::vector<LossType>& AllLossTypes() {
  static const std::vector<LossType> kTypes = [] {
    std::vector<LossType> types;
    for (const LossEntry& entry : kLosses) types.push_back(entry.type);
    return types;
  }();
  return kTypes;
}

const char* LossTypeToString(LossType type) {
  for (const LossEntry& entry : kLosses) {
    if (entry.type == type) return entry.name;
  }
  return "unknown";
}

bool StringToLossType(const std::string& name, LossType* type) {
  for (const LossEntry& entry : kLosses) {
    if (name == entry.name) {
      *type = entry.type;
      return true;
    }
  }
  return false;
}

LossType ParseLossType(const std::string& name) {
  LossType type = LossType::kTrivial;
  if (StringToLossType(name, &type)) return type;
  std::vector<std::string> valid;
  for (const LossEntry& entry : kLosses) valid.push_back(entry.name);
  throw InputError("unknown loss '" + name + "'; valid losses: " + Join(valid));
}

void LossOptions::Validate() const {
  if (type == LossType::kTrivial) return;
  CheckScale(std::string("the ") + LossTypeToString(type) + " loss scale",
             scale_mm);
  if (type == LossType::kTolerant) {
    CheckScale("the tolerant loss's second scale", scale2_mm);
  }
}

std::unique_ptr<ceres::LossFunction> MakeLoss(const LossOptions& options) {
  options.Validate();
  const double c = options.scale_mm;
  switch (options.type) {
    case LossType::kTrivial:
      return std::make_unique<ceres::TrivialLoss>();
    case LossType::kHuber:
      return std::make_unique<ceres::HuberLoss>(c);
    case LossType::kSoftLOne:
      return std::make_unique<ceres::SoftLOneLoss>(c);
    case LossType::kCauchy:
      return std::make_unique<ceres::CauchyLoss>(c);
    case LossType::kArctan:
      return std::make_unique<ceres::ArctanLoss>(c * c);
    case LossType::kTolerant:
      return std::make_unique<ceres::TolerantLoss>(
          c * c, options.scale2_mm * options.scale2_mm);
    case LossType::kTukey:
      return std::make_unique<ceres::TukeyLoss>(c);
  }
  LOG(FATAL) << "unhandled loss type " << static_cast<int>(options.type);
  return nullptr;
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
  throw InputError(std::string("the ") + LossTypeToString(loss.type) +
                   " loss with scale " + scale + " mm rejected " +
                   std::to_string(total - kept) + " of " +
                   std::to_string(total) + " " + what +
                   ", leaving fewer than " + std::to_string(min_kept) +
                   "; the scale is too small for these residuals, choose a "
                   "larger one");
}

}  // namespace ciscal
