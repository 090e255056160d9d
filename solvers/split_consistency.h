#ifndef CISCAL_SOLVERS_SPLIT_CONSISTENCY_H_
#define CISCAL_SOLVERS_SPLIT_CONSISTENCY_H_

#include <vector>

#include "core/point_cloud.h"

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

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_SPLIT_CONSISTENCY_H_
