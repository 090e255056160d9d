#ifndef CISCAL_SOLVERS_ROBUST_LOSS_H_
#define CISCAL_SOLVERS_ROBUST_LOSS_H_

#include <ceres/loss_function.h>

#include <memory>
#include <string>
#include <vector>

namespace ciscal {

// A robust loss rho(s) on a squared residual norm s = |r|^2, as Ceres defines
// it (the cost of a residual block is 1/2 rho(s)).
//
// Scales are distances in mm, the same for every loss: `scale_mm` is the
// residual norm c at which the loss starts to depart from least squares, and
// each loss is built as c^2 f(s / c^2), so that for |r| << c it is s (all
// but the tolerant loss, which ignores residuals below c and then grows as s):
//   huber   s <= c^2 ? s : 2 c |r| - c^2       (HuberLoss(c))
//   softl1  2 c^2 (sqrt(1 + s / c^2) - 1)      (SoftLOneLoss(c))
//   cauchy  c^2 log(1 + s / c^2)               (CauchyLoss(c))
//   arctan  c^2 atan(s / c^2)                  (ArctanLoss(c^2))
//   tukey   c^2/3 (1 - (1 - s / c^2)^3), s <= c^2, else c^2/3  (TukeyLoss(c))
//   tolerant b log(1 + e^((s - a) / b)) - b log(1 + e^(-a / b)),
//            a = c^2, b = scale2_mm^2          (TolerantLoss(a, b))
//   trivial s (plain least squares; scales are ignored)
enum class LossType {
  kTrivial,
  kHuber,
  kSoftLOne,
  kCauchy,
  kArctan,
  kTolerant,
  kTukey,
};

// Every loss, in the order of the table in robust_loss.cc (the order the
// apps list and run them in).
const std::vector<LossType>& AllLossTypes();

// "trivial", "huber", "softl1", "cauchy", "arctan", "tolerant", "tukey", as
// Ceres' *ToString / StringTo* (StringToLossType returns false on an unknown
// name and leaves *type alone).
const char* LossTypeToString(LossType type);
bool StringToLossType(const std::string& name, LossType* type);
// StringToLossType that throws InputError, listing the valid names.
LossType ParseLossType(const std::string& name);

struct LossOptions {
  LossType type = LossType::kTrivial;
  double scale_mm = 1.0;
  double scale2_mm = 1.0;  // the tolerant loss's width; ignored by the others

  // Throws InputError on a non-positive or non-finite scale the loss uses.
  void Validate() const;
};

// Builds the loss (validating the options first).
std::unique_ptr<ceres::LossFunction> MakeLoss(const LossOptions& options);

// The same loss with every scale multiplied by `factor` (> 0). A residual
// block of n points whose loss is built with scale c sqrt(n) weighs the
// block's mean squared point distance as a single point of scale c would.
LossOptions ScaledLossOptions(const LossOptions& options, double factor);

// The robust weight of a squared residual norm s relative to a zero
// residual, rho'(s) / rho'(0): 1 for least squares and for inliers,
// decreasing towards 0 for outliers. A null loss is least squares.
double RobustWeight(const ceres::LossFunction* loss, double squared_norm);

// A residual block counts as rejected by the robust loss when its
// RobustWeight at the solution is below this: it pulls on the estimate with
// half the force or less of a least-squares residual of the same size. For
// the Huber loss that is |r| > 2c, softl1 |r| > 1.73c, Cauchy, arctan |r| > c,
// Tukey |r| > 0.54c. Least squares and the tolerant loss (whose weight grows
// with s) reject nothing.
constexpr double kRejectedWeight = 0.5;

// Throws InputError when the loss rejected so many of `total` residual blocks
// (`what`, e.g. "frames") that fewer than `min_kept` remain: the scale is too
// small for the data, and the estimate would rest on (almost) nothing.
void CheckKept(const LossOptions& loss, const std::string& what, int kept,
               int total, int min_kept);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_ROBUST_LOSS_H_
