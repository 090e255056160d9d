#include "solvers/pose_quality.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/error.h"

namespace ciscal {
namespace {

double TranslationSpreadMm(const std::vector<Rigid3>& poses) {
  double max_squared = 0.0;
  for (size_t i = 0; i < poses.size(); ++i) {
    for (size_t j = i + 1; j < poses.size(); ++j) {
      max_squared = std::max(
          max_squared,
          (poses[i].translation() - poses[j].translation()).squaredNorm());
    }
  }
  return std::sqrt(max_squared);
}

}  // namespace

PoseQuality CheckPoseQuality(const std::vector<Rigid3>& poses,
                             const PoseQualityOptions& options) {
  options.pivot.Validate();
  if (!(options.min_translation_mm >= 0.0)) {
    throw InputError("the minimum translation must be >= 0 mm, got " +
                     std::to_string(options.min_translation_mm));
  }
  PoseQuality quality;
  quality.num_frames = static_cast<int>(poses.size());
  if (quality.num_frames < options.pivot.min_frames) {
    throw InputError("pivot calibration needs at least " +
                     std::to_string(options.pivot.min_frames) +
                     " frames, the recording has " +
                     std::to_string(quality.num_frames));
  }
  quality.rotation_spread_deg = RotationSpreadDeg(poses);
  quality.translation_spread_mm = TranslationSpreadMm(poses);
  const bool turned =
      quality.rotation_spread_deg >= options.pivot.min_rotation_deg;
  const bool moved =
      quality.translation_spread_mm >= options.min_translation_mm;
  if (turned && moved) return quality;
  char message[512];
  std::snprintf(
      message, sizeof(message),
      "the pose recording is not usable for pivot calibration: %s (the tool "
      "turned through %.2f degrees at most, at least %.1f are needed; its "
      "origin moved %.2f mm at most, at least %.1f are needed); %s",
      turned
          ? "the poses barely moved"
          : (moved ? "too little rotation" : "too little rotation and motion"),
      quality.rotation_spread_deg, options.pivot.min_rotation_deg,
      quality.translation_spread_mm, options.min_translation_mm,
      moved ? "pivot the tool further about its tip"
            : "was the tool held still, or is this the wrong transform (a "
              "fixed reference)?");
  throw InputError(message);
}

}  // namespace ciscal
