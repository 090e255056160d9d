#ifndef CISCAL_SOLVERS_TRACKER_ERROR_MODEL_H_
#define CISCAL_SOLVERS_TRACKER_ERROR_MODEL_H_

#include <cstdint>
#include <string>
#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/optim/robust_loss.h"
#include "ciscal/solvers/pivot/pivot_types.h"
#include "ciscal/solvers/pivot/pivot_uncertainty_types.h"
#include "ciscal/solvers/uncertainty/pivot_correlated_covariance.h"

namespace ciscal {

// The part of a tip's and post's error that one recording cannot average
// out: the tracker's own spatially varying error. A tracker measures a
// marker at x as x + e(x), e a smooth field fixed for a session (its
// calibration residual, warm-up, the room); frames average the noise, not
// e. Recordings of one tool on different occasions therefore differ by more
// than any within-recording covariance allows.
//
// Model: e is a zero-mean Gaussian field with independent components,
// squared-exponential covariance
//   Cov(e_i(x), e_j(y)) = (accuracy^2 / 3) exp(-|x - y|^2 / (2 l^2)) d_ij,
// so accuracy_mm is the 3D RMS of a marker's error over the volume (what
// NDI states), and l its correlation length. A smooth field displaces a
// tool's markers almost rigidly: its pose at origin c moves by
// dp = e(c) and turns by dw = curl e(c) / 2 (the rotation of a displacement
// field), so its tip R t + p moves by dp + dw x R t: a 400 mm tip turns
// the field's gradient into millimetres. The pivot estimate responds
// linearly, d[tip; post] = -H^-1 sum_k w_k [R_k  -I]^T (dp_k + dw_k x R_k
// tip), with H and w_k the pose model's (see
// pivot_correlated_covariance.h). The field is represented by
// num_modes random Fourier modes (frequencies ~ N(0, I / l^2), fixed by
// `seed`), each with a cosine and a sine coefficient vector ~ N(0, I), and
// the covariance of [tip; post] is propagated through them exactly: cheap
// (two K x 6 x modes products) and deterministic. TrackerErrorModel
// (ciscal/solvers/pivot/pivot_uncertainty_types.h) holds accuracy, length,
// modes, seed.

// The part of TrackerFieldResponse (below) that depends on the poses and
// the model only: the modes' frequencies, each frame's cell of l / 8 and the
// modes' phases at the cells' mean tool origins. Estimates from the same
// poses share it (empty when accuracy_mm is 0).
struct TrackerFieldSample {
  Eigen::Matrix3Xd frequencies;    // 3 x M
  std::vector<int> cell_of;        // per frame, its cell
  Eigen::MatrixXd cosines, sines;  // cells x M
};
TrackerFieldSample SampleTrackerField(const std::vector<Rigid3>& poses,
                                      const TrackerErrorModel& model);

// How [tip; post] responds to the field's coefficients: a 6 x 6M matrix
// (6 x 0 when accuracy_mm is 0) whose product with its transpose is
// TrackerErrorCovariance. Two estimates from the same poses share the field,
// so their difference responds with the difference of their responses.
// `field`, when given, is SampleTrackerField(poses, model).
Eigen::MatrixXd TrackerErrorResponse(const std::vector<Rigid3>& poses,
                                     const PivotEstimate& estimate,
                                     const LossOptions& loss,
                                     const TrackerErrorModel& model,
                                     const TrackerFieldSample* field = nullptr);

// The covariance of [tip; post] (6 x 6, mm^2) that the model's field adds to
// a pose-model estimate (algebraic, pose or marker model: the marker model
// responds to a smooth field as its poses do) fitted with `loss`. Zero when
// accuracy_mm is 0.
Eigen::Matrix<double, 6, 6> TrackerErrorCovariance(
    const std::vector<Rigid3>& poses, const PivotEstimate& estimate,
    const LossOptions& loss, const TrackerErrorModel& model);

// The same response for any pose-model estimator with p parameters (p x
// 6M): frame k moves its estimating equations by response[k] (p x 3: w_k
// A_k^T W_k, A_k the residual's Jacobian, W_k its weighting in the tracker
// frame) times the displacement of its tip, dp_k + dw_k x arms[k] (arms[k] =
// R_k tip); `information` is H (p x p). The multi-pivot solve's
// (ciscal/solvers/digitization/multi_pivot.h), with a post per episode.
Eigen::MatrixXd TrackerFieldResponse(
    const std::vector<Rigid3>& poses,
    const std::vector<Eigen::MatrixXd>& response, const std::vector<Vec3>& arms,
    const Eigen::MatrixXd& information, const TrackerErrorModel& model);

// TrackerFieldResponse with the sample of its poses.
Eigen::MatrixXd TrackerFieldResponse(
    const TrackerFieldSample& sample,
    const std::vector<Eigen::MatrixXd>& response, const std::vector<Vec3>& arms,
    const Eigen::MatrixXd& information, const TrackerErrorModel& model);

// The total uncertainty: the within-recording (correlation-aware) one plus
// the tracker's, C = C_within + C_tracker. The tracker part is a model, not
// an estimate, so the 95% quantile's degrees of freedom grow by
// Satterthwaite's rule, nu (tr C / tr C_within)^2 (over the post block);
// the bandwidth, autocorrelation and effective frames are the within part's.
CorrelatedPivotUncertainty AddTrackerError(
    const CorrelatedPivotUncertainty& within,
    const Eigen::Matrix<double, 6, 6>& tracker);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_TRACKER_ERROR_MODEL_H_
