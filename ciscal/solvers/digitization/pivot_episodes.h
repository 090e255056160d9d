#ifndef CISCAL_SOLVERS_PIVOT_EPISODES_H_
#define CISCAL_SOLVERS_PIVOT_EPISODES_H_

#include <string>
#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/optim/loss_scale.h"

namespace ciscal {

// Segmentation of a landmark-digitizing recording (a stylus pivoting on
// several points in turn) into pivot episodes.
//
// An episode is a stretch of frames in which the tip stays put while the
// shaft moves: with x_k = F_k tip the tip's position in frame k, every
// frame of the episode that is "on" lies within `gate` of the episode's
// anchor (the running mean of its on-frames), it spans at least `window_s`,
// and the tool origin moves at least `min_shaft_motion_mm` from where it was
// in the episode's first frame. PLUS's landmark detector uses the same rule
// with a fixed 1.5 mm and 30 mm over 1 s; here the gate is
//   gate = max(gate_mm, sigma sqrt(chi2_3^-1(gate_quantile)))
// with sigma sqrt(chi2_3^-1(q)) the radius holding the share q of the tip's
// noise (EstimateTipNoise: its effective degrees of freedom, not 3: the
// tip's error of a tracked tool is mostly across the shaft), so that a noisy
// tracker's frames are not cut off their point. An episode also needs half
// a window of on-frames (a transit that turns the tool about a point it
// passes twice is no pivot). Off-frames for at most
// `max_interruption_s` between on-frames (a short slip) stay inside the
// episode as slip frames; a still moment (tool held on the point) consists
// of on-frames and does not end it. Frames outside every episode are
// transit frames (the tip moved by more than the gate since the frame
// before) or still frames (it did not: the tool rests, or is held on a point
// without pivoting).
//
// The tip is not known before the calibration: SeedPivotTip gives one from
// windows of `window_s` frames that pivot (the origin moves by
// min_shaft_motion_mm; the window's least-squares pivot fits within three
// times the best window's RMS), the component-wise median of their tips,
// with the noise of their residuals. The pipeline (landmark_digitization.h)
// refines the tip jointly and segments again.
struct PivotEpisodeOptions {
  double frame_rate_hz = 20.0;  // the frames carry no time stamps
  double window_s = 1.0;
  double gate_mm = 1.5;
  double gate_quantile = 0.999;
  double min_shaft_motion_mm = 30.0;
  double max_interruption_s = 0.5;

  // Throws InputError naming the first bad option.
  void Validate() const;
  int WindowFrames() const;        // at least 5
  int InterruptionFrames() const;  // at least 1
};

enum class PivotFrameUse {
  kEpisode,  // an on-frame of an episode
  kSlip,     // inside an episode, the tip off its point
  kTransit,  // outside the episodes, the tip moving
  kStill,    // outside the episodes, the tool not moving
};
const char* PivotFrameUseName(PivotFrameUse use);

struct PivotEpisode {
  int first_frame = 0;  // first and last on-frame
  int last_frame = 0;
  std::vector<int> frames;       // on-frames, ascending
  std::vector<int> slip_frames;  // off-frames inside, ascending
  Vec3 point = Vec3::Zero();     // mean of x_k over the on-frames
  double shaft_motion_mm = 0.0;
};

struct PivotSegmentation {
  std::vector<PivotEpisode> episodes;  // in time order
  std::vector<PivotFrameUse> use;      // per frame
  double gate_mm = 0.0;
};

// The noise of tip positions about their points, robustly
// (EstimateNoiseScale) with the residuals' effective degrees of freedom
// (EffectiveDof). Throws InputError with fewer than 2 residuals.
NoiseScale EstimateTipNoise(const std::vector<Vec3>& residuals_mm);

// Episodes for a given tip (tool frame) and the noise of its positions
// (nullptr: the gate is gate_mm). Validates the options.
PivotSegmentation SegmentPivotEpisodes(const std::vector<Rigid3>& poses,
                                       const Vec3& tip, const NoiseScale* noise,
                                       const PivotEpisodeOptions& options);

struct PivotTipSeed {
  Vec3 tip = Vec3::Zero();
  NoiseScale noise;  // of the pivoting windows' tip positions at `tip`
  int windows = 0;   // windows that pivot
};

// Throws InputError when no window pivots (names what was looked for).
PivotTipSeed SeedPivotTip(const std::vector<Rigid3>& poses,
                          const PivotEpisodeOptions& options);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_PIVOT_EPISODES_H_
