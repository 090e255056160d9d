#ifndef CISCAL_SIM_SYNTHETIC_MULTI_PIVOT_H_
#define CISCAL_SIM_SYNTHETIC_MULTI_PIVOT_H_

#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/sim/random.h"

namespace ciscal {

// Landmark-digitizing recordings: a stylus pivots on several
// posts in turn, as when a user touches landmarks on a phantom. Per post,
// 1-3 s of pivoting (tilt about two axes and spin, sinusoids of amplitude
// 20-40 degrees with random phases, about one sweep a second), possibly
// interrupted by a still moment (the tool held in one pose) and by a short
// slip (the tip leaves the post by a half-sine bump and comes back); between
// posts a transit in which the tip is lifted and carried to the next post
// while the tool turns to its next pose. Optionally the last episode
// revisits the first post, and a share of the pivoting frames is slipped
// in runs (the "10% slipped frames"). The markers carry independent
// noise plus an AR(1) orientation error about their centroid, as
// ciscal/sim/synthetic_realistic.h: neighbouring frames' errors are alike.
//
// Every draw is one statement (the order of a function's arguments is
// unspecified, so Vec3(d(rng), d(rng), d(rng)) differs between compilers).
struct MultiPivotScenario {
  int num_posts = 4;
  // Posts uniform in a cube of this half size about `center`, at least
  // min_post_separation_mm apart.
  double post_half_size_mm = 80.0;
  double min_post_separation_mm = 25.0;
  Vec3 center = Vec3(0.0, 0.0, -1500.0);
  int num_markers = 4;
  double marker_half_size_mm = 40.0;
  double tip_offset_mm = 150.0;  // tip at (0, 0, -tip_offset_mm)
  // Frame rate uniform in [rate_min_hz, rate_max_hz], once per recording.
  double rate_min_hz = 20.0;
  double rate_max_hz = 60.0;
  // Per episode: pivoting duration and amplitude, uniform in the ranges.
  double pivot_min_s = 1.0;
  double pivot_max_s = 3.0;
  double angle_min_deg = 20.0;
  double angle_max_deg = 40.0;
  double transit_min_s = 0.6;
  double transit_max_s = 1.5;
  double transit_lift_mm = 30.0;
  // Per episode, with this probability: a still moment of still_min..max s,
  double still_probability = 0.5;
  double still_min_s = 0.2;
  double still_max_s = 0.6;
  // and a short slip of slip_min..max s, height slip_min..max mm.
  double slip_probability = 0.5;
  double slip_min_s = 0.05;
  double slip_max_s = 0.25;
  double slip_min_mm = 4.0;
  double slip_max_mm = 10.0;
  // Adds an episode on post 0 at the end.
  bool revisit_first = false;
  // Slipped runs of 3..8 frames, heights slip_min..max mm, together about
  // this share of the pivoting frames.
  double slipped_fraction = 0.0;
  // Held still at the start and at the end (the tool resting on the table).
  double rest_s = 0.5;
  double noise_sigma_mm = 0.15;  // independent marker noise per axis
  // AR(1) orientation error about the markers' centroid, per axis: standard
  // deviation (degrees) and correlation time (seconds).
  double orientation_error_deg = 0.1;
  double orientation_correlation_s = 0.25;
  // A smooth tracker error field of this 3D RMS (RandomSmoothErrorField,
  // new per recording, drawn after everything else so that the rest of the
  // recording is the same with or without it): every marker at x is
  // measured at x + e(x). 0: none.
  double field_accuracy_mm = 0.0;
  double field_length_mm = 200.0;
  int field_modes = 256;
};

// What a frame of the recording is.
enum class MultiPivotFrameKind {
  kRest,     // at the start or end, tool lying still, tip on no post
  kTransit,  // carried between posts
  kPivot,    // pivoting on a post
  kStill,    // held still on a post, inside an episode
  kSlip,     // the tip off its post, inside an episode
};

struct MultiPivotEpisodeTruth {
  int post = 0;
  int first_frame = 0;  // its first and last frame on the post
  int last_frame = 0;
};

struct MultiPivotRecording {
  double rate_hz = 0.0;
  PointCloud geometry;  // tool frame; the tip is `tip`
  Vec3 tip = Vec3::Zero();
  std::vector<Vec3> posts;         // tracker frame, in order of first visit
  std::vector<Rigid3> poses;       // true poses
  std::vector<PointCloud> frames;  // measured markers
  std::vector<MultiPivotFrameKind> kinds;
  std::vector<int> episode_of_frame;             // -1 outside the episodes
  std::vector<MultiPivotEpisodeTruth> episodes;  // in time order
};

// CHECKs the scenario's ranges.
MultiPivotRecording GenerateMultiPivotRecording(
    const MultiPivotScenario& scenario, Rng* rng);

}  // namespace ciscal

#endif  // CISCAL_SIM_SYNTHETIC_MULTI_PIVOT_H_
