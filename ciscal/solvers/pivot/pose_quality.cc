#include "ciscal/solvers/pivot/pose_quality.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "ciscal/core/error.h"
#include "ciscal/solvers/pivot/pose_spread.h"

namespace ciscal {

PoseQuality MeasurePoseQuality(const std::vector<Rigid3>& poses) {
  PoseQuality quality;
  quality.num_frames = static_cast<int>(poses.size());
  const PoseSpread spread = MeasurePoseSpread(poses);
  quality.rotation_spread_deg = spread.rotation_deg;
  quality.translation_spread_mm = spread.translation_mm;
  return quality;
}

void CheckPoseQuality(const PoseQuality& quality,
                      const PoseQualityOptions& options) {
  options.pivot.Validate();
  if (!(options.min_translation_mm >= 0.0)) {
    throw InputError("the minimum translation must be >= 0 mm, got " +
                     std::to_string(options.min_translation_mm));
  }
  if (quality.num_frames < options.pivot.min_frames) {
    throw InputError("pivot calibration needs at least " +
                     std::to_string(options.pivot.min_frames) +
                     " frames, the recording has " +
                     std::to_string(quality.num_frames));
  }
  const bool turned =
      quality.rotation_spread_deg >= options.pivot.min_rotation_deg;
  const bool moved =
      quality.translation_spread_mm >= options.min_translation_mm;
  if (turned && moved) return;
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
