#ifndef CISCAL_SOLVERS_LOSS_SCALE_H_
#define CISCAL_SOLVERS_LOSS_SCALE_H_

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "ciscal/solvers/optim/robust_loss.h"

namespace ciscal {

// The p-quantile of the chi-square distribution with `dof` degrees of
// freedom (p in (0, 1), dof >= 1), to 1e-10 relative.
double ChiSquareQuantile(double p, double dof);

// The noise level of inlier residuals, estimated robustly from residual
// norms r_k = |e_k| whose squares are, for inliers, sigma^2 chi^2_dof (dof 3
// for a 3-D point error; 3n - 3 for a frame's n marker errors after its
// rotation is fitted).
//
// Iterates sigma <- median{r_k : r_k <= R95(sigma)} / sqrt(chi2_dof^-1(0.475)),
// R95(sigma) = sqrt(chi2_dof^-1(0.95)) sigma, from the plain median estimate
// median(r) / sqrt(chi2_dof^-1(0.5)) (1.538 for dof 3), until it settles;
// R95 is kept at least at the median of all residuals.
// The median of the residuals inside the 95% radius is the 0.475 quantile of
// the inlier distribution, so the fixed point is consistent for Gaussian
// inliers however many outliers lie outside the radius; the plain median is
// not (with 28% outliers it sits at the inliers' 69% quantile, 25% high
// for dof 3). A median rather than a truncated mean of squares, because the
// residuals near the radius, inliers or not, then do not move it.
struct NoiseScale {
  double dof = 3.0;        // of r_k^2 / sigma^2 for inliers
  double sigma_mm = 0.0;   // one residual component's standard deviation
  double radius_mm = 0.0;  // R95(sigma): 95% of inlier norms lie inside it
  int inliers = 0;         // residuals inside the radius
  int iterations = 0;
  bool converged = false;  // relative change below 1e-6 within the limit

  // The radius holding the fraction `quantile` of inlier norms:
  // sigma sqrt(chi2_dof^-1(quantile)).
  double Radius(double quantile) const;
};

// `initial_sigma_mm` > 0 starts the iteration there instead of at the plain
// median estimate. The result is at least kMinNoiseSigmaMm. Throws
// InputError with fewer than 2 residuals.
inline constexpr double kMinNoiseSigmaMm = 1e-6;
NoiseScale EstimateNoiseScale(const std::vector<double>& residual_norms_mm,
                              double dof, double initial_sigma_mm = 0.0);
// The same from the norms sorted in increasing order (for callers that
// estimate repeatedly from the same norms).
NoiseScale EstimateNoiseScaleSorted(const std::vector<double>& sorted_norms_mm,
                                    double dof, double initial_sigma_mm = 0.0);

// The residual norm, in units of the loss's scale, at which the loss's
// robust weight rho'(s) / rho'(0) falls to kRejectedWeight: 2 for huber,
// sqrt(3) for softl1, 1 for cauchy and arctan, 0.541 for tukey. 0 for the
// trivial and tolerant losses, which reject nothing (the tolerant loss's
// weight grows with the residual: it is not an outlier loss).
double RejectionPoint(LossType loss);

// How a loss scale was chosen.
enum class LossScaleSource {
  kGiven,  // a number given by the user
  kAuto,   // from the data, see AutoLossScale
  kNone,   // least squares: no scale
};
const char* LossScaleSourceName(LossScaleSource source);

// The loss scale chosen from the data: c = radius / RejectionPoint(loss),
// `radius` the inlier noise's radius at the chosen quantile
// (NoiseScale::Radius) of the loss's residual (for the marker model divided
// by sqrt(n), as the joint model's loss acts on a frame's RMS marker
// distance). Every loss then rejects (weight below kRejectedWeight) exactly
// the residuals outside that radius, whatever its shape; the scale is the
// same for every loss up to that factor. Throws InputError for the trivial
// and tolerant losses (no outlier scale).
double AutoLossScale(LossType loss, double radius_mm);

// The effective degrees of freedom of |e|^2 for a Gaussian error e of
// covariance C (Satterthwaite): |e|^2 is about g chi^2_h with
// h = trace(C)^2 / trace(C^2), 3 for isotropic noise, 2 for noise in a plane,
// 1 along a line. Estimated from `scatter` = sum_k e_k e_k^T over `samples`
// errors, corrected for the small-sample bias of the ratio; 3 with fewer
// than 3 samples or a zero scatter.
double EffectiveDof(const Eigen::Matrix3d& scatter, int samples);

// What the robust estimators report about their loss scale.
struct LossScaleReport {
  double scale_mm = 0.0;  // the number the loss was built with
  LossScaleSource source = LossScaleSource::kGiven;
  NoiseScale noise;  // the estimated inlier noise (auto), or of the fit
  // Frames whose robust weight at the solution is >= kRejectedWeight.
  double inlier_fraction = 0.0;
  // Refinements run while the scale settled (1 for a given scale), whether
  // it settled, and the quantile whose radius the auto scale rejects beyond.
  int refinements = 0;
  bool settled = true;
  double quantile = 0.0;
};

// What a pivot method whose loss scale can come from the data reports beside
// its estimate (PivotEstimate::robust); `used` is false for the others.
struct RobustReport {
  bool used = false;
  LossOptions loss;  // as used: scale_mm is the number chosen
  LossScaleReport scale;
  bool consensus = false;  // started from PivotConsensus
  uint64_t seed = 0;       // the consensus's
  int consensus_samples = 0;
  // Per frame, the loss's weight rho'(s_k) / rho'(0) at the solution, and
  // the mean of rho'(s_k) (1 for least squares; see pivot_robust.h).
  std::vector<double> frame_weights;
  double mean_loss_slope = 1.0;
};

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_LOSS_SCALE_H_
