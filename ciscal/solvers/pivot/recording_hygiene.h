#ifndef CISCAL_SOLVERS_RECORDING_HYGIENE_H_
#define CISCAL_SOLVERS_RECORDING_HYGIENE_H_

#include <string>
#include <vector>

#include "ciscal/core/point_cloud.h"

namespace ciscal {

// Frames of a pivot recording that add nothing true to the calibration:
//
// - static frames: runs of at least `min_static_run` frames in which no point
//   of the tool between its origin and its tip moved further from the run's
//   first pose than the gate, max(|p_k - p_a|, |F_k tip - F_a tip|) < gate
//   (the tool rests; every frame after the first repeats the first's
//   equation with the same error, as in the last ~35 frames of the shared
//   real recording). All but the run's first frame are reported.
// - transit frames: the frames before the tip first reaches the post and
//   after it last leaves it (residual |F_k tip - post| above `off_post_mm`)
//   in which the tip travels (moved more than the gate since the frame
//   before): the tool being brought onto the post or taken away. Frames off
//   the post in between are slips, which the robust loss rejects.
//
// SlicerIGT gates poses by a fixed 3 mm / 5 degrees of motion against the
// last accepted frame, which also thins out slow but useful pivoting; here
// the gate is relative to the recording's own noise: `gate_sigmas` times
// the pose residuals' noise sigma (LossScaleReport::noise), so that a pose
// that differs from the anchor's by less than one frame's own error counts
// as the same pose.
struct HygieneOptions {
  double gate_sigmas = 1.0;
  int min_static_run = 5;
  void Validate() const;  // throws InputError
};

struct RecordingHygiene {
  std::vector<int> static_frames;   // ascending
  std::vector<int> transit_frames;  // ascending
  double gate_mm = 0.0;
};

// `tip`, `post` and `noise_sigma_mm` from a (robust) pivot estimate;
// `off_post_mm` the residual beyond which a frame is off the post (e.g. the
// radius at which the robust loss rejects). Throws InputError on bad
// options or a non-positive noise sigma.
RecordingHygiene CheckRecordingHygiene(const std::vector<Rigid3>& poses,
                                       const Vec3& tip, const Vec3& post,
                                       double noise_sigma_mm,
                                       double off_post_mm,
                                       const HygieneOptions& options = {});

// Ascending frame indices as a count and ranges, e.g.
// "55: 420-421, 489-523, 721-734" or "1: 7"; "0" when empty.
std::string FormatFrameRanges(const std::vector<int>& frames);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_RECORDING_HYGIENE_H_
