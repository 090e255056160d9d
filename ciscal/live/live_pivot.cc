#include "ciscal/live/live_pivot.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "ciscal/core/error.h"
#include "ciscal/core/string_util.h"
#include "ciscal/solvers/pivot/pivot_consensus.h"

namespace ciscal {

void LivePivotOptions::Validate() const {
  if (method == nullptr || method->needs != PivotInputKind::kPoses) {
    throw InputError("live calibration needs a pivot method on poses");
  }
  calibration.Validate();
  hygiene.Validate();
  if (!(target_r95_mm >= 0.0)) {
    throw InputError("the target 95% radius must be >= 0 mm, got " +
                     std::to_string(target_r95_mm));
  }
  if (first_estimate_frames < 3 || min_step_frames < 1 || !(growth > 0.0)) {
    throw InputError(
        "the re-estimation schedule needs first_estimate_frames >= 3, "
        "min_step_frames >= 1 and growth > 0");
  }
  if (max_kept_frames < 2 * first_estimate_frames) {
    throw InputError("max_kept_frames must be >= 2 * first_estimate_frames (" +
                     std::to_string(2 * first_estimate_frames) + "), got " +
                     std::to_string(max_kept_frames));
  }
  if (!(hint_ratio >= 0.0 && hint_ratio <= 1.0)) {
    throw InputError("the hint ratio must be between 0 and 1, got " +
                     std::to_string(hint_ratio));
  }
}

LivePivot::LivePivot(const LivePivotOptions& options) : options_(options) {
  options_.Validate();
}

GateDecision LivePivot::Gate(const Rigid3& pose, const Rigid3& anchor,
                             const Rigid3& previous) const {
  if (!options_.gate || !estimate_) return GateDecision::kKept;
  const Vec3& tip = estimate_->pivot.tip;
  const double moved =
      std::max((pose.translation() - anchor.translation()).norm(),
               (pose * tip - anchor * tip).norm());
  if (moved < gate_mm_) return GateDecision::kStill;
  if (off_post_mm_ > 0.0 &&
      (pose * tip - estimate_->pivot.post).norm() > off_post_mm_ &&
      (pose * tip - previous * tip).norm() > gate_mm_) {
    return GateDecision::kTransit;
  }
  return GateDecision::kKept;
}

void LivePivot::UpdateAxisRotation(const Rigid3& pose) {
  const Eigen::AngleAxisd relative(kept_.front().linear().transpose() *
                                   pose.linear());
  const Vec3 rotation_deg = relative.axis() * relative.angle() * 180.0 / M_PI;
  axis_min_ = axis_min_.cwiseMin(rotation_deg);
  axis_max_ = axis_max_.cwiseMax(rotation_deg);
  status_.axis_rotation_deg = axis_max_ - axis_min_;
  const Vec3& range = status_.axis_rotation_deg;
  int least = 0;
  range.minCoeff(&least);
  status_.hint = range[least] < options_.hint_ratio * range.maxCoeff()
                     ? std::string("rotate more about the tool's ") +
                           "xyz"[least] + " axis"
                     : "";
}

GateDecision LivePivot::Keep(const Rigid3& pose, int frame,
                             double timestamp_s) {
  anchor_ = pose;
  if (kept_.empty()) {  // never more than the bound, never reallocated
    kept_.reserve(options_.max_kept_frames);
    kept_frames_.reserve(options_.max_kept_frames);
    kept_timestamps_s_.reserve(options_.max_kept_frames);
  }
  const int passed = status_.kept + status_.thinned;  // this pose's ordinal
  if (passed % status_.stride != 0) {
    ++status_.thinned;
    return GateDecision::kThinned;
  }
  if (status_.kept == options_.max_kept_frames) {
    // Every second pose: the kept ordinals stay the multiples of the stride.
    size_t to = 0;
    for (size_t from = 0; from < kept_.size(); from += 2, ++to) {
      kept_[to] = kept_[from];
      kept_frames_[to] = kept_frames_[from];
      kept_timestamps_s_[to] = kept_timestamps_s_[from];
    }
    status_.thinned += static_cast<int>(kept_.size() - to);
    kept_.resize(to);
    kept_frames_.resize(to);
    kept_timestamps_s_.resize(to);
    status_.stride *= 2;
    if (passed % status_.stride != 0) {
      ++status_.thinned;
      return GateDecision::kThinned;
    }
  }
  kept_.push_back(pose);
  kept_frames_.push_back(frame);
  kept_timestamps_s_.push_back(timestamp_s);
  status_.kept = static_cast<int>(kept_.size());
  return GateDecision::kKept;
}

GateDecision LivePivot::Add(const Rigid3& pose, int frame, double timestamp_s) {
  ++status_.received;
  GateDecision decision = GateDecision::kKept;
  if (anchor_) decision = Gate(pose, *anchor_, *previous_);
  previous_ = pose;
  if (decision == GateDecision::kStill) {
    ++status_.still;
    return decision;
  }
  if (decision == GateDecision::kTransit) {
    ++status_.transit;
    return decision;
  }
  decision = Keep(pose, frame, timestamp_s);
  UpdateAxisRotation(pose);
  const int passed = status_.kept + status_.thinned;
  const int step =
      status_.estimates == 0
          ? options_.first_estimate_frames
          : std::max<int>(options_.min_step_frames,
                          std::ceil(options_.growth * passed_at_estimate_));
  if (passed - passed_at_estimate_ >= step) Reestimate();
  return decision;
}

int LivePivot::GateEarlyFrames() {
  if (!options_.gate || kept_.empty()) return 0;
  size_t to = 1;
  for (size_t from = 1; from < kept_.size(); ++from) {
    // Before the gate, every pose received was kept (up to the stride).
    const GateDecision decision =
        Gate(kept_[from], kept_[to - 1], kept_[from - 1]);
    if (decision == GateDecision::kKept) {
      kept_[to] = kept_[from];
      kept_frames_[to] = kept_frames_[from];
      kept_timestamps_s_[to] = kept_timestamps_s_[from];
      ++to;
    } else {
      ++(decision == GateDecision::kStill ? status_.still : status_.transit);
    }
  }
  const int dropped = static_cast<int>(kept_.size() - to);
  kept_.resize(to);
  kept_frames_.resize(to);
  kept_timestamps_s_.resize(to);
  status_.kept = static_cast<int>(to);
  anchor_ = kept_.back();
  return dropped;
}

void LivePivot::Reestimate() {
  ++status_.estimates;
  status_.estimated_frames = status_.kept;
  passed_at_estimate_ = status_.kept + status_.thinned;
  try {
    estimate_ =
        EstimatePivotFromPoses(*options_.method, kept_, options_.calibration);
  } catch (const InputError& error) {
    // Too little rotation yet, typically: keep collecting.
    status_.estimate_problem = error.what();
    status_.target_reached = false;
    return;
  }
  status_.estimate_problem.clear();
  const PivotEstimate& estimate = *estimate_;
  status_.rotation_spread_deg = estimate.pivot.rotation_spread_deg;
  status_.tip_r95_mm = Radius95(HeadlineTip(estimate));
  status_.post_r95_mm = Radius95(HeadlinePost(estimate));
  const NoiseScale noise =
      EstimatePoseNoise(kept_, estimate.pivot.tip, estimate.pivot.post);
  gate_mm_ = options_.hygiene.gate_sigmas * noise.sigma_mm;
  const double off_post = noise.Radius(0.999);
  // NaN radii (no uncertainty) fail both comparisons below.
  const double r95 = std::max(status_.tip_r95_mm, status_.post_r95_mm);
  off_post_mm_ = r95 < off_post ? off_post : 0.0;
  status_.target_reached = options_.target_r95_mm > 0.0 &&
                           r95 < options_.target_r95_mm &&
                           status_.rotation_spread_deg >=
                               options_.calibration.pivot.min_rotation_deg;
  if (!early_gated_) {
    early_gated_ = true;
    if (GateEarlyFrames() > 0) Reestimate();
  }
}

std::string LivePivot::ProgressLine() const {
  const LiveStatus& s = status_;
  std::string line = StringPrintf(
      "frames %d kept / %d received (still %d, transit %d%s); rotation about "
      "tool x y z %.0f %.0f %.0f deg",
      s.kept, s.received, s.still, s.transit,
      s.thinned > 0 ? StringPrintf(", thinned %d", s.thinned).c_str() : "",
      s.axis_rotation_deg.x(), s.axis_rotation_deg.y(),
      s.axis_rotation_deg.z());
  if (!s.hint.empty()) line += " (" + s.hint + ")";
  if (!s.estimate_problem.empty()) {
    line += "; not yet: " + s.estimate_problem;
  } else if (estimate_) {
    line += StringPrintf(
        "; spread %.1f deg; 95%% radius tip %.3f mm, post "
        "%.3f mm",
        s.rotation_spread_deg, s.tip_r95_mm, s.post_r95_mm);
  }
  return line;
}

}  // namespace ciscal
