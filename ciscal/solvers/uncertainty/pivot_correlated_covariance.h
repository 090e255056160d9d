#ifndef CISCAL_SOLVERS_PIVOT_CORRELATED_COVARIANCE_H_
#define CISCAL_SOLVERS_PIVOT_CORRELATED_COVARIANCE_H_

#include <Eigen/Core>
#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/optim/robust_loss.h"
#include "ciscal/solvers/pivot/pivot_types.h"
#include "ciscal/solvers/pivot/pivot_uncertainty_types.h"
#include "ciscal/solvers/registration/point_uncertainty.h"

namespace ciscal {

// The covariance of a pivot estimate when the per-frame errors are
// correlated in time (a tracker's drift, a hand's slow tremor, a slowly
// slipping tip), as in real recordings: there the closed-form residuals of
// neighbouring frames are almost equal (lag-1 autocorrelation 0.98 on the
// scikit-surgery recording) and 1151 frames hold about 50 independent ones,
// so sigma^2 (J^T J)^-1, which assumes independent frames, is far too small.
//
// Every pivot estimator here solves estimating equations
//   sum_k s_k(theta) = 0,   s_k = w_k J_k^T e_k,
// with e_k frame k's residuals, J_k their Jacobian in theta and w_k the
// robust loss's weight rho'(|e_k|^2) (IRLS form, weights held fixed). With
// H = sum_k w_k J_k^T J_k (for the marker model the Schur complement that
// profiles out frame k's rotation) the estimate moves by
//   theta_hat - theta ~ sum_k psi_k,   psi_k = H^-1 s_k
// (psi_k: frame k's influence), so Cov(theta_hat) = sum_{k,m} E[psi_k psi_m^T]
// (the sandwich H^-1 S H^-1). It is estimated by the Bartlett-kernel
// long-run covariance of Newey and West (1987),
//   C = c sum_{|l| <= L} (1 - |l| / (L + 1)) sum_k psi_k psi_{k+l}^T,
// the bandwidth M = L + 1 from Andrews' (1991) AR(1) plug-in
//   M = 1.1447 (alpha K)^(1/3),
//   alpha = sum_a 4 rho_a^2 v_a^2 / ((1 - rho_a)^6 (1 + rho_a)^2)
//           / sum_a v_a^2 / (1 - rho_a)^4
// over the components a of psi (rho_a their lag-1 autocorrelation, v_a the
// AR(1) innovation variance; rho_a from the lags whose pooled
// autocorrelation stands above its noise level 2 sqrt(tr G_0^2) / (tr G_0
// sqrt(K)), G_0 the lag-0 scatter of the pooled rows: Bartlett's (1946)
// standard error of a sample autocorrelation, for a white vector series;
// for the tip's own bandwidth also from blocks of L lags whose summed
// autocorrelation stands 3 noise levels, 3 sqrt(L) of one lag's, above
// zero, rho from two consecutive blocks, whichever builds up longer),
// and c the small-sample correction. The psi_k are computed at the estimate
// and sum to zero, so under independent errors (Var s_k proportional to
// H_k) the estimator's expectation falls short of the truth T H^-1 T^T (T
// the map to (tip, post)) by exactly
//   X(M) = sum_{k,m} (1 - |k - m| / M)_+ T H^-1 H_k H^-1 H_m H^-1 T^T,
// and c divides out the share 1 - tr X(M) / tr T H^-1 T^T. When every frame
// weighs the same (H_k = H / K) that share is Kiefer and Vogelsang's (2005)
// fixed-b mean 1 - b + b^2 / 3 of the Bartlett kernel, b = M / K, and at
// M = 1 it is one minus the leverage lev of the lag-0 sandwich, tr T H^-1
// (sum_k H_k H^-1 H_k) H^-1 T^T / tr T H^-1 T^T. Scaling lev by M instead (b =
// M lev) would assume that the frames' information stays the same across the
// bandwidth; a hand's sweep repeats within it, which made the region too wide
// (`correlated`: 98.7% coverage).
//
// A robust loss does not shrink this covariance by down-weighting frames:
// weights enter H and s_k alike, so a uniform weight cancels, and a frame
// kept with weight w still counts with its whole scatter w e_k.
//
// The 95% region uses the estimate's own randomness: with nu = min(K - 2,
// 1.5 K / M) effective degrees of freedom (the Bartlett estimator's variance
// is 4/3 b of its square), the Hotelling quantile 3 nu / (nu - 2) F(3, nu -
// 2) replaces chi^2_3(0.95) = 7.815.
//
// The result never claims more precision than the estimate's own
// independent-noise covariance (PivotEstimate::tip, post, when valid): on a
// short clean recording that one, from a sigma pooled over every residual,
// is the better estimate (12 frames leave the sandwich about 5 degrees of
// freedom); a robust fit's one shrinks with the frames it down-weights, so
// there the sandwich wins.
struct CorrelatedCovarianceOptions {
  // Bartlett lags L; negative chooses M = L + 1 from the data (Andrews).
  int bandwidth = -1;
  // Multiplies Andrews' MSE-optimal bandwidth: coverage needs less bias
  // than MSE does.
  double bandwidth_factor = 2.0;
  // The fitted decay rate phi is clamped to this.
  double max_autocorrelation = 0.99;
  // M is at most this share of the frames,
  double max_bandwidth_fraction = 0.5;
  // and the truncation correction 1 / recovery at most this.
  double max_truncation_correction = 3.0;
};

// The long-run covariance of a series of influence vectors.
struct LongRunCovariance {
  Eigen::MatrixXd covariance;      // correlation-aware, corrected
  Eigen::MatrixXd covariance_iid;  // lag 0 only, leverage-corrected
  int bandwidth = 0;               // L, lags used
  double lag1_autocorrelation =
      0.0;                          // of the influence, pooled over components
  double degrees_of_freedom = 0.0;  // nu
};

// `influence` is p x K (column k = psi_k, frames in time order); `leverage`
// the mean leverage lev above (1 / K when every frame weighs the same).
// `components` selects the rows the bandwidth is chosen from (all when
// empty). Without the frames' information at hand the correction's share
// is 1 - b + b^2 / 3, b = min(1, M lev); the pivot models below use tr X(M).
// CHECKs K >= 2.
LongRunCovariance EstimateLongRunCovariance(
    const Eigen::MatrixXd& influence, double leverage,
    const std::vector<int>& components = {},
    const CorrelatedCovarianceOptions& options = {});

// The Bartlett kernel's sum sum_{|l| < m} (1 - |l| / m) Gamma_l of the
// columns of x (p x K), Gamma_l = sum_k x_{k+l} x_k^T, by moving sums in
// O(K p^2) whatever m >= 1 (lag by lag it is O(K m p^2), and m grows with K).
Eigen::MatrixXd BartlettSum(const Eigen::MatrixXd& x, double m);

// Hotelling's 95% quantile for a 3D region whose covariance has nu degrees
// of freedom: 3 nu / (nu - 2) F_{3, nu - 2}(0.95); 7.815 as nu -> infinity.
double Hotelling3Quantile95(double nu);

// P(T^2 > t2) for Hotelling's T^2 of a 3D mean whose covariance has nu
// degrees of freedom (chi^2_3 as nu -> infinity). CHECKs nu > 2.
double Hotelling3PValue(double t2, double nu);

// A 3D point's uncertainty with its 95% ellipsoid taken at `quantile`
// instead of chi^2_3(0.95).
PointUncertainty MakePointUncertaintyAt(const Eigen::Matrix3d& covariance,
                                        double quantile);

// Sets tip and post from the covariance's blocks at their quantiles.
void RedrawRegions(CorrelatedPivotUncertainty* uncertainty);

// The algebraic and pose models: theta = (tip, post), e_k = R_k tip + p_k -
// post, J_k = [R_k  -I]; `loss` is the one the estimate was fitted with
// (trivial for the closed form). Uses estimate.pivot.tip and post; with the
// trivial loss, the frames in estimate.rejected_frames (a method that drops
// frames by a rule of its own) are left out.
CorrelatedPivotUncertainty PoseModelCorrelatedUncertainty(
    const std::vector<Rigid3>& poses, const PivotEstimate& estimate,
    const LossOptions& loss, const CorrelatedCovarianceOptions& options = {});

// The covariance of a - b, (tip_a - tip_b, post_a - post_b), for two
// pose-model estimates from the same poses (e.g. the weighted and the
// isotropic model), each with the loss it was fitted with: the sandwich of
// their stacked estimating equations, so what they share cancels. With no
// independent-noise floor.
CorrelatedPivotUncertainty PoseModelDifferenceUncertainty(
    const std::vector<Rigid3>& poses, const PivotEstimate& a,
    const LossOptions& loss_a, const PivotEstimate& b,
    const LossOptions& loss_b, const CorrelatedCovarianceOptions& options = {});

// The joint marker model (RefinePivotJoint's estimate: its geometry, poses,
// tip and post): theta = (h_1..h_n, post), h_j = g_j - tip, e_kj = G_kj -
// R_k h_j - post, the per-frame loss on sum_j |e_kj|^2 at scale c sqrt(n);
// each frame's rotation is profiled out of H (frame 0's is the gauge), and
// its score needs no correction for it since it is stationary in the
// rotation at the solution. tip = -mean_j h_j.
CorrelatedPivotUncertainty MarkerModelCorrelatedUncertainty(
    const std::vector<PointCloud>& frames, const PivotEstimate& estimate,
    const LossOptions& loss, const CorrelatedCovarianceOptions& options = {});

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_PIVOT_CORRELATED_COVARIANCE_H_
