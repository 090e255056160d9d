#include "ciscal/solvers/optim/loss_scale.h"

#include <glog/logging.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "ciscal/core/error.h"

namespace ciscal {
namespace {

// The regularised lower incomplete gamma function P(a, x): its power series
// below x = a + 1, the continued fraction of Q = 1 - P above (Lentz), both
// converging fast there.
double RegularizedGammaP(double a, double x) {
  if (x <= 0.0) return 0.0;
  const double log_prefix = a * std::log(x) - x - std::lgamma(a);
  constexpr double kEpsilon = 1e-15;
  if (x < a + 1.0) {
    double term = 1.0 / a;
    double sum = term;
    for (int n = 1; n < 1000 && std::abs(term) > kEpsilon * std::abs(sum);
         ++n) {
      term *= x / (a + n);
      sum += term;
    }
    return sum * std::exp(log_prefix);
  }
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a;
  double c = 1.0 / kTiny;
  double d = 1.0 / b;
  double h = d;
  for (int n = 1; n < 1000; ++n) {
    const double an = -n * (n - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < kEpsilon) break;
  }
  return 1.0 - std::exp(log_prefix) * h;
}

}  // namespace

double ChiSquareQuantile(double p, double dof) {
  CHECK(p > 0.0 && p < 1.0) << p;
  CHECK_GE(dof, 1.0);
  // A noise estimate asks for the same few quantiles at every iteration of
  // every refit: the last ones are remembered, per thread.
  struct Recent {
    double p = 0.0, dof = 0.0, quantile = 0.0;
  };
  thread_local std::array<Recent, 8> recent;
  thread_local size_t next = 0;
  for (const Recent& r : recent) {
    if (r.p == p && r.dof == dof) return r.quantile;
  }
  // The CDF is increasing: bracket the quantile, then bisect.
  double low = 0.0;
  double high = dof + 10.0 * std::sqrt(2.0 * dof) + 10.0;
  while (RegularizedGammaP(0.5 * dof, 0.5 * high) < p) high *= 2.0;
  for (int i = 0; i < 200 && high - low > 1e-10 * high; ++i) {
    const double mid = 0.5 * (low + high);
    (RegularizedGammaP(0.5 * dof, 0.5 * mid) < p ? low : high) = mid;
  }
  const double quantile = 0.5 * (low + high);
  recent[next] = {p, dof, quantile};
  next = (next + 1) % recent.size();
  return quantile;
}

double NoiseScale::Radius(double quantile) const {
  return sigma_mm * std::sqrt(ChiSquareQuantile(quantile, dof));
}

NoiseScale EstimateNoiseScale(const std::vector<double>& residual_norms_mm,
                              double dof, double initial_sigma_mm) {
  // Sorted once, the median of the residuals inside a radius is a lookup.
  std::vector<double> sorted = residual_norms_mm;
  std::sort(sorted.begin(), sorted.end());
  return EstimateNoiseScaleSorted(sorted, dof, initial_sigma_mm);
}

NoiseScale EstimateNoiseScaleSorted(const std::vector<double>& sorted_norms_mm,
                                    double dof, double initial_sigma_mm) {
  const std::vector<double>& sorted = sorted_norms_mm;
  if (sorted.size() < 2) {
    throw InputError(
        "estimating the noise level needs at least 2 residuals, "
        "got " +
        std::to_string(sorted.size()));
  }
  auto median_of_first = [&](size_t count) {
    return count % 2 == 1 ? sorted[count / 2]
                          : 0.5 * (sorted[count / 2 - 1] + sorted[count / 2]);
  };
  auto count_inside = [&](double radius) {
    return static_cast<size_t>(
        std::upper_bound(sorted.begin(), sorted.end(), radius) -
        sorted.begin());
  };
  const double radius_factor = std::sqrt(ChiSquareQuantile(0.95, dof));
  const double truncated_median = std::sqrt(ChiSquareQuantile(0.475, dof));
  const double median = median_of_first(sorted.size());
  NoiseScale scale;
  scale.dof = dof;
  scale.sigma_mm = initial_sigma_mm > 0.0
                       ? initial_sigma_mm
                       : median / std::sqrt(ChiSquareQuantile(0.5, dof));
  constexpr int kMaxIterations = 100;
  while (scale.sigma_mm > 0.0 && scale.iterations < kMaxIterations) {
    ++scale.iterations;
    const size_t inside = count_inside(radius_factor * scale.sigma_mm);
    if (inside == 0) break;
    const double next = median_of_first(inside) / truncated_median;
    const double change = std::abs(next - scale.sigma_mm);
    scale.sigma_mm = next;
    if (change <= 1e-6 * next) {
      scale.converged = true;
      break;
    }
  }
  // Never more than half the residuals outside the 95% radius: with few
  // residuals the iteration can otherwise shrink onto the smallest ones.
  scale.sigma_mm = std::max(scale.sigma_mm, median / radius_factor);
  // Exact data (a synthetic recording without noise) has residuals at the
  // rounding level; a nanometre floor keeps the scale usable.
  scale.sigma_mm = std::max(scale.sigma_mm, kMinNoiseSigmaMm);
  scale.radius_mm = radius_factor * scale.sigma_mm;
  scale.inliers = static_cast<int>(count_inside(scale.radius_mm));
  return scale;
}

double EffectiveDof(const Eigen::Matrix3d& scatter, int samples) {
  if (samples < 3) return 3.0;
  // For S = scatter / n of n zero-mean Gaussian samples,
  //   E tr(S)^2 = tr(C)^2 + 2 tr(C^2) / n,
  //   E tr(S^2) = tr(C^2) (1 + 1/n) + tr(C)^2 / n;
  // solved for tr(C)^2 and tr(C^2), since the plain ratio of a few samples
  // is biased towards 1.
  const double n = samples;
  const Eigen::Matrix3d s = scatter / n;
  const double trace_squared = s.trace() * s.trace();
  const double squares = (s * s).trace();
  const double c_squares =
      (squares - trace_squared / n) / (1.0 + 1.0 / n - 2.0 / (n * n));
  const double c_trace_squared = trace_squared - 2.0 * c_squares / n;
  if (!(c_squares > 0.0)) return 3.0;
  return std::clamp(c_trace_squared / c_squares, 1.0, 3.0);
}

namespace {

double BisectRejectionPoint(LossType loss_type) {
  if (loss_type == LossType::kTrivial || loss_type == LossType::kTolerant) {
    return 0.0;
  }
  // The weight decreases in |r| for every other loss: bisect on the unit
  // scale loss.
  const std::unique_ptr<ceres::LossFunction> loss =
      MakeLoss(LossOptions{loss_type, 1.0, 1.0});
  double low = 0.0;
  double high = 100.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (low + high);
    (RobustWeight(loss.get(), mid * mid) >= kRejectedWeight ? low : high) = mid;
  }
  return 0.5 * (low + high);
}

}  // namespace

double RejectionPoint(LossType loss_type) {
  // Bisected once per loss: the automatic scale asks for it at every
  // refinement.
  static const std::map<LossType, double>* const points = [] {
    auto* table = new std::map<LossType, double>;
    for (LossType type : AllLossTypes()) {
      (*table)[type] = BisectRejectionPoint(type);
    }
    return table;
  }();
  return points->at(loss_type);
}

const char* LossScaleSourceName(LossScaleSource source) {
  switch (source) {
    case LossScaleSource::kGiven:
      return "given";
    case LossScaleSource::kAuto:
      return "auto";
    case LossScaleSource::kNone:
      return "none";
  }
  return "unknown";
}

double AutoLossScale(LossType loss, double radius_mm) {
  const double point = RejectionPoint(loss);
  if (point <= 0.0) {
    throw InputError(
        std::string("the ") + LossTypeToString(loss) +
        " loss rejects no residual, so no loss scale can be chosen from the "
        "data (auto); " +
        (loss == LossType::kTolerant
             ? "its weight grows with the residual (it is not an outlier "
               "loss); give its scales in mm"
             : "it needs no scale"));
  }
  CHECK_GT(radius_mm, 0.0);
  return radius_mm / point;
}

}  // namespace ciscal
