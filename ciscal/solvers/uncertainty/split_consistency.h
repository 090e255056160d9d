#ifndef CISCAL_SOLVERS_SPLIT_CONSISTENCY_H_
#define CISCAL_SOLVERS_SPLIT_CONSISTENCY_H_

#include <functional>
#include <utility>
#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/optim/robust_loss.h"
#include "ciscal/solvers/pivot/pivot_types.h"
#include "ciscal/solvers/uncertainty/pivot_honest_uncertainty.h"
#include "ciscal/solvers/uncertainty/tracker_error_model.h"

namespace ciscal {

// Whether a method's claimed uncertainty is honest on a recording without
// ground truth: split the recording into K contiguous parts, estimate the
// post and its sigmas from each part alone, and compare the parts' scatter
// with what their sigmas allow:
//   sqrt( sum_i sum_a ((p_ia - pbar_a) / sigma_ia)^2 / (3 (K - 1)) ),
// pbar_a the inverse-variance weighted mean of axis a over the parts. About
// 1 when the sigmas are right (it is the square root of a chi^2 with
// 3 (K - 1) degrees of freedom over its mean), far above 1 when they claim
// too much. Parts are never independent in a real recording (one tracker,
// one tool), so a value near 1 is necessary for honest sigmas, not
// sufficient.

// [begin, end) frame ranges of `num_parts` contiguous parts of equal size
// (the first ones one frame longer when `num_frames` does not divide).
std::vector<std::pair<int, int>> ContiguousParts(int num_frames, int num_parts);

// The statistic above; CHECKs at least two parts, equal sizes and
// positive sigmas.
double SplitScatter(const std::vector<Vec3>& posts,
                    const std::vector<Vec3>& sigmas_mm);

// A pose-recording calibration: the estimate and the loss it was fitted
// with (trivial for the closed form).
using PoseCalibration = std::function<std::pair<PivotEstimate, LossOptions>(
    const std::vector<Rigid3>&)>;

// One contiguous part calibrated alone, with its honest uncertainty.
struct PartCalibration {
  int begin = 0;  // frames [begin, end)
  int end = 0;
  PivotEstimate estimate;
  HonestUncertainty honest;
};

std::vector<PartCalibration> CalibrateParts(const std::vector<Rigid3>& poses,
                                            int num_parts,
                                            const PoseCalibration& calibrate,
                                            const TrackerErrorModel& tracker);

// SplitScatter of the parts' posts against their independent-noise,
// within-recording and total sigmas.
struct SplitScatters {
  double iid = 0.0;
  double within = 0.0;
  double total = 0.0;
};
SplitScatters SplitScattersOf(const std::vector<PartCalibration>& parts);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_SPLIT_CONSISTENCY_H_
