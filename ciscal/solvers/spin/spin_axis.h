#ifndef CISCAL_SOLVERS_SPIN_AXIS_H_
#define CISCAL_SOLVERS_SPIN_AXIS_H_

#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/spin/spin_types.h"
#include "ciscal/solvers/uncertainty/pivot_correlated_covariance.h"

namespace ciscal {

// The shaft axis from a spin recording by the fixed-shaft model: the
// shaft's direction in the tracker frame stays put while the tool twists
// about it, R_k a = d for the tool's orientations R_k, the shaft axis a
// (tool frame) and its direction d (tracker frame), both unit. With the
// tracker's orientation error R_k Exp(w_k) (tool frame) and the hand's
// wobble (a tilt t_k of the shaft across d),
//   R_k a = d + e_k,   e_k = R_k (w_k x a) + t_k x d   (first order),
// and for independent isotropic w_k the maximum-likelihood estimate
// minimises sum_k |R_k a - d|^2 = sum_k (2 - 2 d^T R_k a): a and d are the
// right and left singular vectors of the largest singular value of
// M = sum_k R_k, exactly, with no iteration (the mean-rotation form of
// Wahba's problem; Markley, J Astronaut Sci 36, 1988). Every frame enters
// once, where PLUS's closed form (ciscal/solvers/spin/spin_axis_plus.h)
// differences neighbouring frames.
//
// Uncertainty: a = a_hat + B alpha, d = d_hat + C beta (B, C unit bases of
// the tangent planes), e_k = R_k a - d with Jacobian J_k = [R_k B, -C]; with
// H = sum_k J_k^T J_k, the independent-frame covariance is sigma^2 H^-1,
// sigma^2 = sum_k |e_k|^2 / (2 K - 4) (e_k has two components across the
// shaft to first order). A hand's wobble and a tracker's drift are
// correlated in time; the correlation-aware covariance is the Bartlett
// long-run covariance of the influences psi_k = H^-1 J_k^T e_k
// (EstimateLongRunCovariance,
// ciscal/solvers/uncertainty/pivot_correlated_covariance.h) with Hotelling's 2D
// quantile at its degrees of freedom. The headline is the larger of the two (as
// the pivot's honest uncertainty, it never claims more precision than the
// independent-frame one).
struct SpinAxisOptions {
  SpinOptions spin;
  // More lags than the pivot's factor 2: at 2 the 95% regions held 79-92%
  // on the correlated scenarios, at 3.5 92-97%, at 4 94-98%
  // (bench/spin_accuracy, 4000 trials, 100-600 frames; README "Spin
  // calibration").
  CorrelatedCovarianceOptions correlated{/*bandwidth=*/-1,
                                         /*bandwidth_factor=*/3.5};
};

struct SpinAxisEstimate {
  Vec3 axis = Vec3::Zero();             // a: unit, tool frame
  Vec3 shaft_direction = Vec3::Zero();  // d: unit, tracker frame
  SpinMotion motion;                    // about `axis`
  double residual_rms_deg = 0.0;        // RMS angle between R_k a and d
  int num_frames = 0;
  AxisUncertainty independent;       // sigma^2 H^-1, chi^2_2(0.95)
  AxisUncertainty correlated;        // long-run covariance, Hotelling
  AxisUncertainty headline;          // the larger 95% radius of the two
  bool headline_correlated = false;  // the headline is `correlated`
  int bandwidth_frames = 0;
  double lag1_autocorrelation = 0.0;
  // K tr(lag-0 covariance) / tr(correlated covariance): how many
  // independent frames the recording is worth.
  double effective_frames = 0.0;
};

// Throws InputError (options.spin): too few frames, too little twist about
// the estimated axis, or a shaft that tilts too much.
SpinAxisEstimate EstimateSpinAxis(const std::vector<Rigid3>& poses,
                                  const SpinAxisOptions& options = {});

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_SPIN_AXIS_H_
