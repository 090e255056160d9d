#ifndef CISCAL_SOLVERS_POSE_QUALITY_H_
#define CISCAL_SOLVERS_POSE_QUALITY_H_

#include <vector>

#include "core/point_cloud.h"
#include "solvers/pivot_algebraic.h"

namespace ciscal {

struct PoseQualityOptions {
  PivotOptions pivot;  // min_frames and min_rotation_deg (15, as PLUS)
  // The tool's origin must move at least this far between two frames. A
  // stylus pivoted through the minimal 15 degrees with its tip only 10 mm
  // from its marker origin still moves 2 * 10 * sin(7.5 deg) = 2.6 mm; less
  // than 2 mm, a few times a tracker's noise (0.25 mm RMS for an NDI
  // Polaris), is a tool held still or a fixed reference recorded by mistake.
  double min_translation_mm = 2.0;
};

// What CheckPoseQuality measured, for the report.
struct PoseQuality {
  int num_frames = 0;
  double rotation_spread_deg = 0.0;  // RotationSpreadDeg
  // The largest distance between two poses' translations (mm).
  double translation_spread_mm = 0.0;
};

// Measures a pose recording before pivot calibration and throws InputError,
// saying what was measured and what is needed, when it has too few frames,
// too little rotation or too little motion. Options set to zero disable a
// check, so the measurement alone is available.
PoseQuality CheckPoseQuality(const std::vector<Rigid3>& poses,
                             const PoseQualityOptions& options = {});

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_POSE_QUALITY_H_
