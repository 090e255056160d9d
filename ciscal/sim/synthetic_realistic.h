#ifndef CISCAL_CORE_SYNTHETIC_REALISTIC_H_
#define CISCAL_CORE_SYNTHETIC_REALISTIC_H_

#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/sim/smooth_error_field.h"
#include "ciscal/sim/synthetic.h"

namespace ciscal {

// Pivot recordings with the time structure of real ones: a
// tracker at ~20 Hz sees a hand sweep the tool smoothly about the post, so
// neighbouring frames are alike; the tip slips for runs of frames, not
// single ones; the recording starts while the tool moves onto the post and
// ends with it held still; the tracker's orientation error drifts slowly
// (a 0.1 degree error at a 400 mm tip is 0.7 mm); and every session has its
// own smooth tracker error field. Each effect is off by default.
struct RealisticPivotScenario {
  int num_markers = 4;
  double marker_half_size_mm = 40.0;
  double tip_offset_mm = 400.0;  // the scikit-surgery stylus' tip is ~400 mm
  int num_frames = 300;          // moving frames, transit included
  // Tilt about two axes and spin, each a sinusoid of amplitude
  // pivot_angle_deg with a random phase; the tilts make `sweeps` cycles.
  double pivot_angle_deg = 30.0;
  double sweeps = 3.0;
  Vec3 post = Vec3(200.0, 200.0, 200.0);
  double noise_sigma_mm = 0.1;  // independent marker noise per axis
  // AR(1) orientation error about the markers' centroid, per axis: this
  // standard deviation (degrees) and correlation time (frames, rho =
  // exp(-1 / time)).
  double orientation_error_deg = 0.0;
  double orientation_correlation_frames = 20.0;
  // Slipped segments: runs of segment_min..segment_max frames, together
  // about this share of the frames after the transit; within a run the tip
  // leaves the post in one direction by a half-sine bump whose height is
  // uniform in [slip_min_mm, slip_max_mm].
  double slipped_fraction = 0.0;
  int segment_min_frames = 3;
  int segment_max_frames = 30;
  double slip_min_mm = 5.0;
  double slip_max_mm = 20.0;
  // The first transit_frames frames bring the tip in a straight line from
  // transit_distance_mm away onto the post.
  int transit_frames = 0;
  double transit_distance_mm = 60.0;
  // Frames appended at the end with the tool held still in its last pose.
  int static_tail_frames = 0;
  // A smooth tracker error field (RandomSmoothErrorField) of this 3D RMS;
  // 0: none.
  double field_accuracy_mm = 0.0;
  double field_length_mm = 200.0;
  int field_modes = 256;
  // The tool's marker geometry (probe frame, tip at (0, 0, -tip_offset_mm));
  // empty draws one. Repeated sessions of one tool pass the same geometry.
  PointCloud geometry;
};

struct RealisticPivotRecording {
  // frames, true poses, geometry, tip, post; outlier_frames = transit and
  // slipped frames (ascending).
  SyntheticPivot recording;
  std::vector<int> transit_frames;
  std::vector<int> slipped_frames;
  std::vector<int> static_frames;
  SmoothErrorField field;  // scale 0 when there is none
};

RealisticPivotRecording GenerateRealisticPivotRecording(
    const RealisticPivotScenario& scenario, Rng* rng);

}  // namespace ciscal

#endif  // CISCAL_CORE_SYNTHETIC_REALISTIC_H_
