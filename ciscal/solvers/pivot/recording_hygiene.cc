#include "ciscal/solvers/pivot/recording_hygiene.h"

#include <algorithm>
#include <cmath>

#include "ciscal/core/error.h"

namespace ciscal {
namespace {

// How far any point of the tool between its origin and its tip moved from
// pose a to pose b (the displacement is affine along the segment, so its
// largest value is at an end).
double Motion(const Rigid3& a, const Rigid3& b, const Vec3& tip) {
  return std::max((a.translation() - b.translation()).norm(),
                  (a * tip - b * tip).norm());
}

}  // namespace

void HygieneOptions::Validate() const {
  if (!(gate_sigmas > 0.0 && std::isfinite(gate_sigmas))) {
    throw InputError("recording hygiene: gate_sigmas must be > 0");
  }
  if (min_static_run < 2) {
    throw InputError("recording hygiene: min_static_run must be >= 2");
  }
}

RecordingHygiene CheckRecordingHygiene(const std::vector<Rigid3>& poses,
                                       const Vec3& tip, const Vec3& post,
                                       double noise_sigma_mm,
                                       double off_post_mm,
                                       const HygieneOptions& options) {
  options.Validate();
  if (!(noise_sigma_mm > 0.0 && std::isfinite(noise_sigma_mm))) {
    throw InputError("recording hygiene: the noise sigma must be > 0 mm");
  }
  const int n = static_cast<int>(poses.size());
  RecordingHygiene hygiene;
  hygiene.gate_mm = options.gate_sigmas * noise_sigma_mm;

  for (int anchor = 0; anchor < n;) {
    int end = anchor + 1;
    while (end < n &&
           Motion(poses[anchor], poses[end], tip) < hygiene.gate_mm) {
      ++end;
    }
    if (end - anchor >= options.min_static_run) {
      for (int k = anchor + 1; k < end; ++k) hygiene.static_frames.push_back(k);
    }
    anchor = end;
  }

  auto off_post = [&](int k) {
    return (poses[k] * tip - post).norm() > off_post_mm;
  };
  auto tip_travels = [&](int k, int previous) {
    return (poses[k] * tip - poses[previous] * tip).norm() > hygiene.gate_mm;
  };
  for (int k = 0; k < n && off_post(k); ++k) {
    if (k + 1 < n && tip_travels(k, k + 1)) hygiene.transit_frames.push_back(k);
  }
  std::vector<int> trailing;
  for (int k = n - 1; k >= 0 && off_post(k); --k) {
    if (k > 0 && tip_travels(k, k - 1)) trailing.push_back(k);
  }
  // A recording entirely off the post has its frames in both lists.
  for (auto it = trailing.rbegin(); it != trailing.rend(); ++it) {
    if (hygiene.transit_frames.empty() || *it > hygiene.transit_frames.back()) {
      hygiene.transit_frames.push_back(*it);
    }
  }
  return hygiene;
}

std::string FormatFrameRanges(const std::vector<int>& frames) {
  std::string text = std::to_string(frames.size());
  for (size_t i = 0; i < frames.size();) {
    size_t j = i;
    while (j + 1 < frames.size() && frames[j + 1] == frames[j] + 1) ++j;
    text += (i == 0 ? ": " : ", ") + std::to_string(frames[i]);
    if (j > i) text += "-" + std::to_string(frames[j]);
    i = j + 1;
  }
  return text;
}

}  // namespace ciscal
