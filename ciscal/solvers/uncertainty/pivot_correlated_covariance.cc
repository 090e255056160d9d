#include "ciscal/solvers/uncertainty/pivot_correlated_covariance.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <memory>

#include "ciscal/solvers/optim/loss_slope.h"
#include "ciscal/solvers/uncertainty/pivot_sandwich_internal.h"
#include "ciscal/solvers/uncertainty/tool_frame.h"

namespace ciscal {
namespace {

// The regularized incomplete beta function I_x(a, b) by its continued
// fraction (modified Lentz), as in Numerical Recipes' betai.
double IncompleteBetaFraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300;
  double c = 1.0;
  double d = 1.0 - (a + b) * x / (a + 1.0);
  d = 1.0 / (std::abs(d) < kTiny ? kTiny : d);
  double h = d;
  for (int m = 1; m <= 300; ++m) {
    for (int odd = 0; odd < 2; ++odd) {
      const double numerator =
          odd == 0
              ? m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m))
              : -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1));
      d = 1.0 + numerator * d;
      d = 1.0 / (std::abs(d) < kTiny ? kTiny : d);
      c = 1.0 + numerator / c;
      if (std::abs(c) < kTiny) c = kTiny;
      h *= d * c;
      if (odd == 1 && std::abs(d * c - 1.0) < 1e-14) return h;
    }
  }
  return h;
}

double RegularizedIncompleteBeta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double front =
      std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
               a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1.0) / (a + b + 2.0)) {
    return front * IncompleteBetaFraction(a, b, x) / a;
  }
  return 1.0 - front * IncompleteBetaFraction(b, a, 1.0 - x) / b;
}

// P(F <= f) for the F distribution with (d1, d2) degrees of freedom.
double FisherCdf(double f, double d1, double d2) {
  return RegularizedIncompleteBeta(d1 / 2.0, d2 / 2.0, d1 * f / (d1 * f + d2));
}

// The pooled autocorrelation of the rows `components` at lags 1, 2, ...
// up to and including the first one below its noise level (the header's:
// 2 / sqrt(K) for one row, less for rows that vary independently); element
// 0 is lag 1.
std::vector<double> PooledAutocorrelation(const Eigen::MatrixXd& series,
                                          const std::vector<int>& components) {
  const int num_frames = static_cast<int>(series.cols());
  double lag0 = 0.0, lag0_squared = 0.0;
  for (int a : components) {
    lag0 += series.row(a).squaredNorm();
    for (int b : components) {
      lag0_squared += std::pow(series.row(a).dot(series.row(b)), 2);
    }
  }
  std::vector<double> acf;
  if (lag0 <= 0.0) return acf;
  const double threshold = 2.0 * std::sqrt(lag0_squared) / lag0 /
                           std::sqrt(static_cast<double>(num_frames));
  for (int l = 1; l < num_frames; ++l) {
    double sum = 0.0;
    for (int a : components) {
      sum += series.row(a)
                 .tail(num_frames - l)
                 .dot(series.row(a).head(num_frames - l));
    }
    acf.push_back(sum / lag0);
    if (acf.back() < threshold) break;
  }
  return acf;
}

// The autocorrelation as c phi^l (l >= 1): an AR(1) error (c = 1) plus
// independent noise (c < 1), fitted to log acf over the lags above noise.
struct Decay {
  double c = 0.0;
  double phi = 0.0;
};

Decay FitDecay(const std::vector<double>& acf, double max_autocorrelation) {
  const int usable = static_cast<int>(acf.size()) - 1;  // last is below noise
  Decay decay;
  if (usable < 1 || acf[0] <= 0.0) return decay;
  if (usable == 1) {
    decay.phi = std::min(acf[0], max_autocorrelation);
    decay.c = 1.0;
    return decay;
  }
  double sl = 0.0, sy = 0.0, sll = 0.0, sly = 0.0;
  for (int l = 1; l <= usable; ++l) {
    const double y = std::log(acf[l - 1]);
    sl += l;
    sy += y;
    sll += l * l;
    sly += l * y;
  }
  const double slope = (usable * sly - sl * sy) / (usable * sll - sl * sl);
  decay.phi = std::clamp(std::exp(slope), 0.0, max_autocorrelation);
  decay.c = std::clamp(std::exp((sy - slope * sl) / usable), 0.0,
                       1.0 / std::max(decay.phi, 1e-12));
  decay.c = std::min(decay.c, 1.0);
  return decay;
}

// A slow component too small at lag 1 to stand above the white part's
// noise can still dominate the long-run variance (the orientation error
// seen through the tip, beside marker noise). Summed over L lags its
// autocorrelation stands above that sum's noise (sqrt(L) times one lag's:
// the lags' estimates are about independent under white noise) sooner.
// Tested at L = 2, 4, ... up to kMaxBlockLags / 2, at 3 noise levels since
// several L are tried; the decay is fitted from the sums of the first block
// and the next, S2 / S1 = phi^L. c = 0 when no block stands out.
constexpr int kMaxBlockLags = 64;

Decay BlockDecay(const Eigen::MatrixXd& series, const std::vector<int>& rows,
                 double max_autocorrelation) {
  const int num_frames = static_cast<int>(series.cols());
  // Frames down the columns: each lag's products are contiguous.
  Eigen::MatrixXd x(num_frames, rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    x.col(i) = series.row(rows[i]).transpose();
  }
  const Eigen::MatrixXd gram = x.transpose() * x;
  const double lag0 = gram.trace();
  Decay decay;
  const int max_lag = std::min(kMaxBlockLags, num_frames / 2);
  if (lag0 <= 0.0 || max_lag < 4) return decay;
  const double sigma =
      gram.norm() / lag0 / std::sqrt(static_cast<double>(num_frames));
  std::vector<double> acf(1, 1.0);
  for (int width = 2; 2 * width <= max_lag; width *= 2) {
    while (static_cast<int>(acf.size()) <= 2 * width) {
      const int l = static_cast<int>(acf.size());
      double sum = 0.0;
      for (int i = 0; i < x.cols(); ++i) {
        sum += x.col(i).tail(num_frames - l).dot(x.col(i).head(num_frames - l));
      }
      acf.push_back(sum / lag0);
    }
    double first = 0.0, second = 0.0;
    for (int l = 1; l <= width; ++l) {
      first += acf[l];
      second += acf[width + l];
    }
    if (first <= 3.0 * sigma * std::sqrt(static_cast<double>(width))) continue;
    const double ratio =
        std::clamp(second / first, 1e-3, std::pow(max_autocorrelation, width));
    decay.phi = std::pow(ratio, 1.0 / width);
    decay.c = std::clamp(
        first * (1.0 - decay.phi) / (decay.phi * (1.0 - ratio)), 0.0, 1.0);
    return decay;
  }
  return decay;
}

// sum_l |l| gamma_l / sum_l gamma_l under the decay model: the time scale
// over which the long-run variance builds up (1 / (1 - rho) for AR(1)).
double BuildUpTime(const Decay& d) {
  const double tail = 2.0 * d.c * d.phi / (1.0 - d.phi);
  return 2.0 * d.c * d.phi / ((1.0 - d.phi) * (1.0 - d.phi)) / (1.0 + tail);
}

// The share of the long-run variance the Bartlett kernel with bandwidth m
// recovers under the decay model.
double BartlettRecovery(const Decay& d, double m) {
  double kept = 1.0, power = 1.0;
  for (int l = 1; l < m; ++l) {
    power *= d.phi;
    kept += 2.0 * d.c * (1.0 - l / m) * power;
  }
  return kept / (1.0 + 2.0 * d.c * d.phi / (1.0 - d.phi));
}

// With zero padding, the moving sums S_t of w consecutive columns of x give
// sum_t S_t S_t^T = sum_l (w - |l|)_+ Gamma_l.
Eigen::MatrixXd MovingSumScatter(const Eigen::MatrixXd& x, int width) {
  const int num_frames = static_cast<int>(x.cols());
  Eigen::MatrixXd scatter = Eigen::MatrixXd::Zero(x.rows(), x.rows());
  if (width <= 0) return scatter;
  Eigen::VectorXd window = Eigen::VectorXd::Zero(x.rows());
  // Window t holds columns [t - width + 1, t], t = 0 .. K + width - 2.
  for (int t = 0; t < num_frames + width - 1; ++t) {
    if (t < num_frames) window += x.col(t);
    if (t >= width) window -= x.col(t - width);
    scatter.selfadjointView<Eigen::Lower>().rankUpdate(window);
  }
  return scatter.selfadjointView<Eigen::Lower>();
}

}  // namespace

// For m = a + f (a whole, 0 <= f < 1), (m - |l|)_+ = (1 - f) (a - |l|)_+ +
// f (a + 1 - |l|)_+ at every whole l.
Eigen::MatrixXd BartlettSum(const Eigen::MatrixXd& x, double m) {
  CHECK_GE(m, 1.0);
  const int whole = static_cast<int>(std::floor(m));
  const double fraction = m - whole;
  Eigen::MatrixXd sum = (1.0 - fraction) * MovingSumScatter(x, whole);
  if (fraction > 0.0) sum += fraction * MovingSumScatter(x, whole + 1);
  return sum / m;
}

double Hotelling3Quantile95(double nu) {
  if (!(nu < 1e7)) return kChiSquare3Dof95;
  CHECK_GT(nu, 2.0)
      << "Hotelling quantile needs more than 2 degrees of freedom";
  const double d2 = nu - 2.0;
  // Bisection on log f: the CDF is monotone.
  double lo = std::log(1e-3), hi = std::log(1e6);
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double was_lo = lo, was_hi = hi;
    (FisherCdf(std::exp(mid), 3.0, d2) < 0.95 ? lo : hi) = mid;
    // Within an ulp the bisection stands still: the remaining steps would
    // repeat this one.
    if (lo == was_lo && hi == was_hi) break;
  }
  return 3.0 * nu / d2 * std::exp(0.5 * (lo + hi));
}

double Hotelling3PValue(double t2, double nu) {
  CHECK_GT(nu, 2.0) << "Hotelling p-value needs more than 2 degrees of freedom";
  const double d2 = std::min(nu, 1e7) - 2.0;
  return 1.0 - FisherCdf(t2 * d2 / (3.0 * (d2 + 2.0)), 3.0, d2);
}

void RedrawRegions(CorrelatedPivotUncertainty* uncertainty) {
  uncertainty->tip =
      MakePointUncertaintyAt(uncertainty->covariance.topLeftCorner<3, 3>(),
                             uncertainty->tip_quantile_95);
  uncertainty->post =
      MakePointUncertaintyAt(uncertainty->covariance.bottomRightCorner<3, 3>(),
                             uncertainty->quantile_95);
}

PointUncertainty MakePointUncertaintyAt(const Eigen::Matrix3d& covariance,
                                        double quantile) {
  PointUncertainty result = MakePointUncertainty(covariance);
  result.semi_axes_95_mm *= std::sqrt(quantile / kChiSquare3Dof95);
  return result;
}

namespace {

// The data's Bartlett bandwidth M and the share of the long-run variance
// the kernel recovers at it (header).
struct BandwidthChoice {
  double m = 1.0;
  int lags = 0;
  double recovery = 1.0;
  double lag1_autocorrelation = 0.0;
};

// With `block_test`, BlockDecay's fit replaces the lag-by-lag one when it
// builds up longer.
BandwidthChoice ChooseBandwidth(const Eigen::MatrixXd& influence,
                                const std::vector<int>& components,
                                const CorrelatedCovarianceOptions& options,
                                bool block_test = false) {
  const int num_frames = static_cast<int>(influence.cols());
  CHECK_GE(num_frames, 2) << "a long-run covariance needs two frames or more";
  std::vector<int> rows = components;
  if (rows.empty()) {
    for (int a = 0; a < influence.rows(); ++a) rows.push_back(a);
  }
  BandwidthChoice choice;
  const std::vector<double> acf = PooledAutocorrelation(influence, rows);
  choice.lag1_autocorrelation = acf.empty() ? 0.0 : acf[0];
  Decay decay = FitDecay(acf, options.max_autocorrelation);
  if (block_test) {
    const Decay block =
        BlockDecay(influence, rows, options.max_autocorrelation);
    if (BuildUpTime(block) > BuildUpTime(decay)) decay = block;
  }
  const double build_up = BuildUpTime(decay);
  choice.m = options.bandwidth >= 0
                 ? options.bandwidth + 1.0
                 : std::clamp(options.bandwidth_factor * 1.1447 *
                                  std::cbrt(build_up * build_up * num_frames),
                              1.0,
                              std::max(1.0, options.max_bandwidth_fraction *
                                                num_frames));
  choice.lags =
      std::min(num_frames - 1, static_cast<int>(std::ceil(choice.m)) - 1);
  choice.recovery = std::max(1.0 / options.max_truncation_correction,
                             BartlettRecovery(decay, choice.m));
  return choice;
}

// `kept`: the share of the truth the Bartlett sum keeps under independent
// errors (header), at least 1/3.
LongRunCovariance FinishLongRunCovariance(const Eigen::MatrixXd& influence,
                                          const BandwidthChoice& choice,
                                          double leverage, double kept) {
  const int num_frames = static_cast<int>(influence.cols());
  LongRunCovariance result;
  result.bandwidth = choice.lags;
  result.lag1_autocorrelation = choice.lag1_autocorrelation;
  const Eigen::MatrixXd gamma0 = influence * influence.transpose();
  const Eigen::MatrixXd sum = BartlettSum(influence, choice.m);
  const double lag0_b = std::min(1.0, leverage);
  result.covariance = sum / (std::max(1.0 / 3.0, kept) * choice.recovery);
  result.covariance_iid = gamma0 / (1.0 - lag0_b + lag0_b * lag0_b / 3.0);
  result.degrees_of_freedom =
      std::max(3.0, std::min(num_frames - 2.0, 1.5 * num_frames / choice.m));
  return result;
}

}  // namespace

LongRunCovariance EstimateLongRunCovariance(
    const Eigen::MatrixXd& influence, double leverage,
    const std::vector<int>& components,
    const CorrelatedCovarianceOptions& options) {
  const BandwidthChoice choice =
      ChooseBandwidth(influence, components, options);
  const double b = std::min(1.0, choice.m * leverage);
  return FinishLongRunCovariance(influence, choice, leverage,
                                 1.0 - b + b * b / 3.0);
}

namespace {

// What a sandwich supplies once the bandwidths are chosen: the lag-0
// leverage and the shares kept (header) at the bandwidth of every
// component and at the tip's own.
struct SmallSampleShares {
  double leverage = 0.0;
  double kept = 1.0;
  double tip_kept = 1.0;
};
using SharesFn = std::function<SmallSampleShares(double m, double tip_m)>;

// The common tail of both models: the influence of every frame on
// (tip, post) (6 x K), the long-run covariance, and the summaries.
CorrelatedPivotUncertainty Summarise(
    const Eigen::MatrixXd& pivot_influence, const SharesFn& shares,
    const PivotEstimate& estimate, const CorrelatedCovarianceOptions& options) {
  // The bandwidth from every component; the tip's block takes the longer of
  // that and its own (orientation error, through the tip's lever, can
  // correlate the tip's influence far longer than the post's, which the
  // weighted pose model takes from the positions). Not the post's own: a
  // small long-correlated part of it hides in its lag-1 autocorrelation yet
  // dominates its long-run variance. The tip's own choice also tests blocks
  // of lags (BlockDecay): behind marker noise its orientation error can hide
  // at lag 1 too (the real_like: trials at tip bandwidth 0 covered
  // 28%). Not the post's: there it pushed `correlated` above 98%.
  const Eigen::MatrixXd tip_influence = pivot_influence.topRows(3);
  const BandwidthChoice all = ChooseBandwidth(pivot_influence, {}, options);
  const BandwidthChoice tip =
      ChooseBandwidth(tip_influence, {}, options, /*block_test=*/true);
  const SmallSampleShares kept = shares(all.m, tip.m);
  const LongRunCovariance lrc =
      FinishLongRunCovariance(pivot_influence, all, kept.leverage, kept.kept);
  const LongRunCovariance own_tip =
      FinishLongRunCovariance(tip_influence, tip, kept.leverage, kept.tip_kept);
  const bool tip_longer = own_tip.bandwidth > lrc.bandwidth;
  const LongRunCovariance& tip_lrc = tip_longer ? own_tip : lrc;
  CorrelatedPivotUncertainty result;
  result.covariance = lrc.covariance;
  if (tip_longer) {
    result.covariance.topLeftCorner<3, 3>() = own_tip.covariance;
  }
  result.bandwidth_frames = lrc.bandwidth;
  result.lag1_autocorrelation = lrc.lag1_autocorrelation;
  result.degrees_of_freedom = lrc.degrees_of_freedom;
  result.quantile_95 = Hotelling3Quantile95(lrc.degrees_of_freedom);
  result.tip_bandwidth_frames = tip_lrc.bandwidth;
  result.tip_degrees_of_freedom = tip_lrc.degrees_of_freedom;
  result.tip_quantile_95 = Hotelling3Quantile95(tip_lrc.degrees_of_freedom);
  const int num_frames = static_cast<int>(pivot_influence.cols());
  const double trace = lrc.covariance.bottomRightCorner<3, 3>().trace();
  const double trace_iid = lrc.covariance_iid.bottomRightCorner<3, 3>().trace();
  result.effective_frames =
      trace > 0.0 ? std::clamp(num_frames * trace_iid / trace, 1.0,
                               static_cast<double>(num_frames))
                  : num_frames;
  // Floor: never claim more than the independent-noise model, whose
  // pooled sigma has many more degrees of freedom (a short clean recording;
  // 12 frames give the sandwich about 5).
  // 12 frames give the sandwich about 5). Per block: the weighted pose
  // model's post can be far better determined than its tip.
  const bool floor_post =
      estimate.post.valid && trace < estimate.post.covariance.trace();
  const bool floor_tip =
      estimate.tip.valid && result.covariance.topLeftCorner<3, 3>().trace() <
                                estimate.tip.covariance.trace();
  if (floor_post || floor_tip) {
    result.covariance.topRightCorner<3, 3>().setZero();
    result.covariance.bottomLeftCorner<3, 3>().setZero();
  }
  if (floor_post) {
    result.covariance.bottomRightCorner<3, 3>() = estimate.post.covariance;
    result.quantile_95 = kChiSquare3Dof95;
    result.model_floor = true;
  }
  if (floor_tip) {
    result.covariance.topLeftCorner<3, 3>() = estimate.tip.covariance;
    result.tip_quantile_95 = kChiSquare3Dof95;
    result.tip_model_floor = true;
  }
  RedrawRegions(&result);
  return result;
}

// FrameTerms (pivot_sandwich_internal.h) of a model with P parameters
// known at compile time: the pose model's per-frame work in fixed-size
// matrices.
template <int P>
struct SizedFrameTerms {
  Eigen::Matrix<double, P, P> irls, exact;
  Eigen::Matrix<double, P, 1> score;
};

// tr X(m) (header) for two (m, rows) pairs at once, fed in time order the
// b_k = [t_j H_kj L_j]_j (t_j = to_pivot_j H_j^-1, H_j^-1 = L_j L_j^T, one
// block per stacked model): sum_{k,l} (1 - |k - l| / m)_+ tr b_k b_l^T over
// the first `rows` rows, by moving sums of floor(m) and floor(m) + 1 of the
// b_k as in BartlettSum. One pass over the frames, keeping O(m) of them.
template <typename Wide>
class BartlettTraces {
 public:
  BartlettTraces(int num_frames, const std::array<double, 2>& m,
                 const std::array<int, 2>& rows, const Wide& zero)
      : num_frames_(num_frames), m_(m), rows_(rows) {
    int longest = 0;
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 2; ++j) {
        widths_[2 * i + j] = static_cast<int>(std::floor(m[i])) + j;
        window_[2 * i + j] = zero;
        longest = std::max(longest, widths_[2 * i + j]);
      }
    }
    ring_.assign(longest, zero);
  }

  // Frame k's b_k, k = 0, 1, ...
  void Add(const Wide& b) {
    Step(&b);
    ring_[k_ % ring_.size()] = b;
    ++k_;
  }

  // The traces, once every frame was added.
  std::array<double, 2> Finish() {
    const int longest = static_cast<int>(ring_.size());
    for (; k_ < num_frames_ + longest - 1; ++k_) Step(nullptr);
    std::array<double, 2> traces;
    for (int i = 0; i < 2; ++i) {
      const double fraction = m_[i] - widths_[2 * i];
      traces[i] = ((1.0 - fraction) * scatter_[2 * i] +
                   fraction * scatter_[2 * i + 1]) /
                  m_[i];
    }
    return traces;
  }

 private:
  // Window k of width w holds frames [k - w + 1, k], k = 0 .. K + w - 2.
  void Step(const Wide* b) {
    for (int i = 0; i < 4; ++i) {
      const int w = widths_[i];
      if (k_ > num_frames_ + w - 2) continue;
      if (b != nullptr) window_[i] += *b;
      if (k_ >= w) window_[i] -= ring_[(k_ - w) % ring_.size()];
      scatter_[i] += window_[i].topRows(rows_[i / 2]).squaredNorm();
    }
  }

  const int num_frames_;
  const std::array<double, 2> m_;
  const std::array<int, 2> rows_;
  std::array<int, 4> widths_;
  std::array<Wide, 4> window_;
  std::array<double, 4> scatter_ = {0.0, 0.0, 0.0, 0.0};
  std::vector<Wide> ring_;
  int k_ = 0;
};

// H^-1 and the influences H^-1 s_k, with the information H = sum_k H_k (or,
// when the exact Hessian of a redescending loss is not positive definite,
// many frames on its descending side, the IRLS one), and the leverage: the
// share by which the lag-0 sandwich of (tip, post) falls short under
// independent, equal-variance errors. Its expectation is
// H^-1 (H - sum_k H_k H^-1 H_k) H^-1 against the truth H^-1, compared in
// trace through `to_pivot` (1 / K when every frame weighs the same). The
// terms are computed twice rather than kept (one p x p matrix per frame was
// most of the memory at 10^6 frames): the second pass, once the bandwidths
// are chosen, gives the shortfall and both Bartlett traces.
// M models fitted to the same frames stack their estimating equations, so
// that H is block diagonal: `frame_terms(k, terms)` fills terms[0 .. M-1]
// (Terms: FrameTerms or SizedFrameTerms<P>, the per-frame work in its P x P
// matrices), and the summary is of sum_m to_pivot[m] theta_m (6 x p each;
// M = 2: the difference of two fits).
template <typename Terms, int M, typename FrameTermsFn>
CorrelatedPivotUncertainty Sandwich(
    int num_frames, int p, const FrameTermsFn& frame_terms,
    const std::array<Eigen::MatrixXd, M>& to_pivot,
    const PivotEstimate& estimate, const CorrelatedCovarianceOptions& options) {
  using Square = decltype(Terms::exact);
  constexpr int P = Square::RowsAtCompileTime;
  std::array<Square, M> exact_sum, irls_sum;
  std::array<Eigen::MatrixXd, M> scores;
  for (int m = 0; m < M; ++m) {
    exact_sum[m] = Square::Zero(p, p);
    irls_sum[m] = Square::Zero(p, p);
    scores[m].resize(p, num_frames);
  }
  std::array<Terms, M> terms;
  for (int k = 0; k < num_frames; ++k) {
    frame_terms(k, terms.data());
    for (int m = 0; m < M; ++m) {
      exact_sum[m] += terms[m].exact;
      irls_sum[m] += terms[m].irls;
      scores[m].col(k) = terms[m].score;
    }
  }
  bool exact_definite = true;
  for (int m = 0; m < M; ++m) {
    exact_definite =
        exact_definite &&
        Eigen::LLT<Eigen::MatrixXd>(Eigen::MatrixXd(exact_sum[m])).info() ==
            Eigen::Success;
  }
  std::array<Eigen::MatrixXd, M> h_inverse;
  std::array<Square, M> h_inverse_p, root;
  std::array<Eigen::Matrix<double, 6, P>, M> t;  // to_pivot H^-1
  Eigen::Matrix<double, 6, 6> pivot_reference =
      Eigen::Matrix<double, 6, 6>::Zero();
  for (int m = 0; m < M; ++m) {
    const Eigen::MatrixXd h = exact_definite ? exact_sum[m] : irls_sum[m];
    h_inverse[m] = h.inverse();
    h_inverse_p[m] = h_inverse[m];
    t[m] = to_pivot[m] * h_inverse[m];
    root[m] = Eigen::LLT<Eigen::MatrixXd>(h_inverse[m]).matrixL();
    pivot_reference += t[m] * to_pivot[m].transpose();
  }
  // Frame by frame, without K-column temporaries.
  Eigen::MatrixXd pivot_influence(6, num_frames);
  for (int k = 0; k < num_frames; ++k) {
    for (int m = 0; m < M; ++m) {
      const Eigen::Matrix<double, P, 1> influence =
          h_inverse_p[m] * scores[m].col(k);
      if (m == 0) {
        pivot_influence.col(k) = to_pivot[m] * influence;
      } else {
        pivot_influence.col(k) += to_pivot[m] * influence;
      }
    }
  }
  using Wide = Eigen::Matrix<double, 6, P == Eigen::Dynamic ? P : M * P>;
  // The frames' second pass: the lag-0 shortfall and both Bartlett traces.
  const auto shares = [&](double all_m, double tip_m) {
    BartlettTraces<Wide> traces(num_frames, {all_m, tip_m}, {6, 3},
                                Wide::Zero(6, M * p));
    double shortfall = 0.0;
    Wide b(6, M * p);
    for (int k = 0; k < num_frames; ++k) {
      frame_terms(k, terms.data());
      for (int m = 0; m < M; ++m) {
        b.middleCols(m * p, p) = t[m] * terms[m].exact * root[m];
      }
      // tr t H_k H^-1 H_k t^T, summed over the stacked models.
      shortfall += b.squaredNorm();
      traces.Add(b);
    }
    const std::array<double, 2> trace = traces.Finish();
    SmallSampleShares result;
    result.leverage = shortfall / pivot_reference.trace();
    result.kept = 1.0 - trace[0] / pivot_reference.trace();
    result.tip_kept =
        1.0 - trace[1] / pivot_reference.topLeftCorner<3, 3>().trace();
    return result;
  };
  return Summarise(pivot_influence, shares, estimate, options);
}

// rho'(s) and rho''(s) of the loss (rho'(0) = 1 for every loss here).
std::pair<double, double> LossDerivatives(const ceres::LossFunction* loss,
                                          double s) {
  if (loss == nullptr) return {1.0, 0.0};
  double rho[3];
  loss->Evaluate(s, rho);
  return {rho[1], rho[2]};
}

std::pair<double, double> LossDerivatives(const LossSlope& loss, double s) {
  double slope, curvature;
  loss.Evaluate(s, &slope, &curvature);
  return {slope, curvature};
}

// Frame k's terms of the pose model at `estimate`'s solution with the loss it
// was fitted with: e_k = R_k tip + p_k - post, J_k = [R_k  -I], whitened by
// S R_k^T for the weighted model. Refers to poses and estimate.
auto PoseModelFrameTerms(const std::vector<Rigid3>& poses,
                         const PivotEstimate& estimate,
                         const LossOptions& loss) {
  const auto rho = std::make_shared<const LossSlope>(loss);
  const bool least_squares = loss.type == LossType::kTrivial;
  return [&poses, &estimate, rho, least_squares](int k,
                                                 SizedFrameTerms<6>* terms) {
    const Vec3& tip = estimate.pivot.tip;
    const Vec3& post = estimate.pivot.post;
    const std::vector<int>& rejected = estimate.rejected_frames;
    const Eigen::Matrix3d& metric = estimate.pose_metric;
    const Eigen::Matrix3d rotation = poses[k].linear();
    Vec3 e = rotation * tip + poses[k].translation() - post;
    Eigen::Matrix<double, 3, 6> j;
    j << rotation, -Eigen::Matrix3d::Identity();
    if (!metric.isIdentity(0.0)) {  // the residual S R_k^T e_k
      const Eigen::Matrix3d whitening = metric * rotation.transpose();
      e = whitening * e;
      j = whitening * j;
    }
    auto [d1, d2] = LossDerivatives(*rho, e.squaredNorm());
    if (least_squares &&
        std::binary_search(rejected.begin(), rejected.end(), k)) {
      d1 = d2 = 0.0;  // a method without a loss left this frame out
    }
    const Eigen::Matrix<double, 6, 1> g = j.transpose() * e;
    terms->irls = d1 * j.transpose() * j;
    terms->exact = terms->irls + 2.0 * d2 * g * g.transpose();
    terms->score = d1 * g;
  };
}

}  // namespace

void MarkerModelFrameTerms(const PointCloud& markers,
                           const Eigen::Matrix3d& rotation,
                           const PointCloud& geometry, const Vec3& tip,
                           const Vec3& post, const ceres::LossFunction* loss,
                           bool profile_rotation, FrameTerms* terms) {
  const int n = geometry.size();
  const int p = 3 * n + 3;
  // Residuals and Jacobians in theta (jt) and in a left rotation increment
  // of R (jr), stacked over the markers.
  Eigen::VectorXd e(3 * n);
  Eigen::MatrixXd jt = Eigen::MatrixXd::Zero(3 * n, p);
  Eigen::MatrixXd jr(3 * n, 3);
  for (int j = 0; j < n; ++j) {
    const Vec3 rh = rotation * (geometry.point(j) - tip);
    e.segment<3>(3 * j) = markers.point(j) - rh - post;
    jt.block<3, 3>(3 * j, 3 * j) = -rotation;
    jt.block<3, 3>(3 * j, 3 * n) = -Eigen::Matrix3d::Identity();
    jr.block<3, 3>(3 * j, 0) = Skew(rh);
  }
  const auto [d1, d2] = LossDerivatives(loss, e.squaredNorm());
  Eigen::MatrixXd hk = jt.transpose() * jt;
  if (profile_rotation) {
    const Eigen::MatrixXd cross = jr.transpose() * jt;
    hk -= cross.transpose() * (jr.transpose() * jr).ldlt().solve(cross);
  }
  // jr^T e = 0 at the solution, so rho'' only adds to the theta block.
  const Eigen::VectorXd g = jt.transpose() * e;
  terms->irls = d1 * hk;
  terms->exact = terms->irls + 2.0 * d2 * g * g.transpose();
  terms->score = d1 * g;
}

CorrelatedPivotUncertainty PoseModelCorrelatedUncertainty(
    const std::vector<Rigid3>& poses, const PivotEstimate& estimate,
    const LossOptions& loss, const CorrelatedCovarianceOptions& options) {
  const int num_frames = static_cast<int>(poses.size());
  CHECK_GE(num_frames, 3);
  return Sandwich<SizedFrameTerms<6>, 1>(
      num_frames, 6, PoseModelFrameTerms(poses, estimate, loss),
      {Eigen::MatrixXd::Identity(6, 6)}, estimate, options);
}

CorrelatedPivotUncertainty PoseModelDifferenceUncertainty(
    const std::vector<Rigid3>& poses, const PivotEstimate& a,
    const LossOptions& loss_a, const PivotEstimate& b,
    const LossOptions& loss_b, const CorrelatedCovarianceOptions& options) {
  const int num_frames = static_cast<int>(poses.size());
  CHECK_GE(num_frames, 3);
  const auto terms_a = PoseModelFrameTerms(poses, a, loss_a);
  const auto terms_b = PoseModelFrameTerms(poses, b, loss_b);
  const auto stacked = [&](int k, SizedFrameTerms<6>* terms) {
    terms_a(k, &terms[0]);
    terms_b(k, &terms[1]);
  };
  // No floor: the independent-noise covariance of a difference is not known.
  return Sandwich<SizedFrameTerms<6>, 2>(
      num_frames, 6, stacked,
      {Eigen::MatrixXd::Identity(6, 6), -Eigen::MatrixXd::Identity(6, 6)},
      PivotEstimate{}, options);
}

CorrelatedPivotUncertainty MarkerModelCorrelatedUncertainty(
    const std::vector<PointCloud>& frames, const PivotEstimate& estimate,
    const LossOptions& loss, const CorrelatedCovarianceOptions& options) {
  const int num_frames = static_cast<int>(frames.size());
  CHECK_GE(num_frames, 3);
  CHECK_EQ(estimate.poses.size(), frames.size());
  const int n = estimate.geometry.size();
  const int p = 3 * n + 3;
  const std::unique_ptr<ceres::LossFunction> rho =
      MakeLoss(ScaledLossOptions(loss, std::sqrt(n)));
  const Vec3& tip = estimate.pivot.tip;
  const Vec3& post = estimate.pivot.post;
  const auto frame_terms = [&](int k, FrameTerms* terms) {
    // Frame 0's rotation is the gauge, not a parameter.
    MarkerModelFrameTerms(frames[k], estimate.poses[k].linear(),
                          estimate.geometry, tip, post, rho.get(), k > 0,
                          terms);
  };
  // The tip relative to the markers (tool_frame.h), free of the gauge.
  Eigen::MatrixXd to_pivot = Eigen::MatrixXd::Zero(6, p);
  to_pivot.topLeftCorner(3, 3 * n) = TipInToolFrameJacobian(
      estimate.geometry, tip, Eigen::Matrix3d::Identity());
  to_pivot.block<3, 3>(3, 3 * n) = Eigen::Matrix3d::Identity();
  return Sandwich<FrameTerms, 1>(num_frames, p, frame_terms, {to_pivot},
                                 estimate, options);
}

}  // namespace ciscal
