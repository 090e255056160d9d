#ifndef CISCAL_LIVE_LIVE_PIVOT_H_
#define CISCAL_LIVE_LIVE_PIVOT_H_

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/methods/pivot_methods.h"
#include "ciscal/solvers/pivot/recording_hygiene.h"

namespace ciscal {

// Pivot calibration while the poses arrive (pivot_live), without any
// protocol: the caller feeds composed poses (ciscal/live/transform_composer.h)
// and asks whether to stop.
//
// Gate. Once an estimate exists, a pose is dropped as
// - still when neither the tool's origin nor its tip (at the current tip
//   estimate) moved further from the last kept pose than the gate,
//   max(|p_k - p_a|, |F_k tip - F_a tip|) < gate_sigmas * sigma, sigma the
//   current estimate's pose noise (ciscal/solvers/pivot/recording_hygiene.h's
//   gate, here against the last kept pose, so a resting tool adds nothing and
//   memory stays bounded);
// - transit when its residual |F_k tip - post| exceeds the 99.9% radius of
//   that noise and the tip moved more than the gate since the pose before
//   (the tool travelling to or from the post), once the estimate's 95%
//   radii are inside that radius (the post is known well enough to judge).
// Poses that arrived before the first estimate (nothing to gate them by
// yet) are gated then, in their order, by the same rule, and the estimate is
// re-run on those that pass.
//
// Memory. At most max_kept_frames poses are kept: when that many are, every
// second one is dropped (thinned) and from then on only every second pose
// that passes the gate is kept, and so on, doubling the stride. The kept
// poses stay spread evenly over the whole stream; an hour at 60 Hz (216000
// poses) with the default 16384 keeps one pose in 16, 0.27 s apart, inside
// the ~1 s over which tracker error is correlated, so the estimate loses
// little. Memory and the cost of one estimate stay bounded for any stream.
//
// Schedule. The method re-runs on the kept poses when the poses that passed
// the gate (kept or thinned) have grown by max(min_step_frames, growth * n)
// since the last estimate at n, the first time at first_estimate_frames: the
// estimate sizes grow geometrically, so N poses cost O(N / growth)
// pose-evaluations in all, not O(N^2), and O(log N) estimates of at most
// max_kept_frames poses each.
//
// Stop. TargetReached() when the last estimate's honest 95% radii of tip and
// post (HeadlineTip/HeadlinePost) are both below target_r95_mm and its
// rotation spread is at least pivot.min_rotation_deg (the estimate itself
// refuses less); target 0 never stops.
//
// Hint. The rotation about each tool axis, as the range of the components of
// the rotation vectors log(R_a^T R_k) (R_a the first kept pose, so in its tool
// frame); the axis with the least range is named when it is below
// hint_ratio times the largest.
struct LivePivotOptions {
  const PivotMethodInfo* method = nullptr;  // a method on poses
  PivotCalibrationOptions calibration;
  double target_r95_mm = 0.5;  // 0: no target
  int first_estimate_frames = 20;
  int min_step_frames = 10;
  double growth = 0.1;
  // Leave still and transit poses out of the estimate; off, every pose is
  // kept, as an offline calibration keeps every frame of a recording.
  bool gate = false;
  HygieneOptions hygiene;  // gate_sigmas
  double hint_ratio = 0.5;
  int max_kept_frames = 16384;  // >= 2 * first_estimate_frames
  void Validate() const;        // throws InputError
};

// kThinned: passed the gate but not kept, by the memory bound's stride.
enum class GateDecision { kKept, kStill, kTransit, kThinned };

struct LiveStatus {
  // received = kept + still + transit + thinned.
  int received = 0;
  int kept = 0;
  int still = 0;
  int transit = 0;
  int thinned = 0;    // passed the gate, dropped by the memory bound
  int stride = 1;     // of the memory bound: 1 keeps every pose that passes
  int estimates = 0;  // runs of the method so far
  int estimated_frames = 0;      // kept poses of the last estimate; 0: none yet
  std::string estimate_problem;  // why the last run refused, else empty
  double rotation_spread_deg = 0.0;       // of the last estimate
  Vec3 axis_rotation_deg = Vec3::Zero();  // about the tool's x, y, z
  std::string hint;         // e.g. "rotate more about the tool's x axis"
  double tip_r95_mm = NAN;  // honest, of the last estimate
  double post_r95_mm = NAN;
  bool target_reached = false;
};

class LivePivot {
 public:
  explicit LivePivot(const LivePivotOptions& options);  // validates

  // Gates one pose, re-estimating when the schedule says so. `frame` is the
  // caller's number for it (kept_frames()), `timestamp_s` its time
  // (kept_timestamps_s()).
  GateDecision Add(const Rigid3& pose, int frame, double timestamp_s = NAN);

  const LiveStatus& status() const { return status_; }
  bool TargetReached() const { return status_.target_reached; }
  // The last estimate, on the status().estimated_frames poses kept then.
  const std::optional<PivotEstimate>& estimate() const { return estimate_; }
  // In the order they arrived; at most max_kept_frames.
  const std::vector<Rigid3>& kept_poses() const { return kept_; }
  const std::vector<int>& kept_frames() const { return kept_frames_; }
  const std::vector<double>& kept_timestamps_s() const {
    return kept_timestamps_s_;
  }

  // One line for the terminal: frames, rotation, hint, radii.
  std::string ProgressLine() const;

 private:
  // `anchor` the last pose that passed the gate, `previous` the pose
  // received before.
  GateDecision Gate(const Rigid3& pose, const Rigid3& anchor,
                    const Rigid3& previous) const;
  // Keeps a pose that passed the gate, unless the stride thins it.
  GateDecision Keep(const Rigid3& pose, int frame, double timestamp_s);
  void Reestimate();
  // Gates the poses kept before the first estimate; returns how many it
  // dropped.
  int GateEarlyFrames();
  void UpdateAxisRotation(const Rigid3& pose);

  LivePivotOptions options_;
  LiveStatus status_;
  std::vector<Rigid3> kept_;
  std::vector<int> kept_frames_;
  std::vector<double> kept_timestamps_s_;
  std::optional<Rigid3> anchor_;    // the last pose that passed the gate
  std::optional<Rigid3> previous_;  // the pose received before
  int passed_at_estimate_ = 0;      // kept + thinned at the last estimate
  bool early_gated_ = false;
  std::optional<PivotEstimate> estimate_;
  double gate_mm_ = 0.0;      // 0: no still gate yet
  double off_post_mm_ = 0.0;  // 0: no transit gate yet
  Vec3 axis_min_ = Vec3::Zero(), axis_max_ = Vec3::Zero();
};

}  // namespace ciscal

#endif  // CISCAL_LIVE_LIVE_PIVOT_H_
