#ifndef CISCAL_SOLVERS_POSE_QUALITY_H_
#define CISCAL_SOLVERS_POSE_QUALITY_H_

#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/pivot/pivot_types.h"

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

// How far a pose recording turned and moved.
struct PoseQuality {
  int num_frames = 0;
  double rotation_spread_deg = 0.0;  // MaxRotationAngleDeg
  // The largest distance between two poses' translations (mm).
  double translation_spread_mm = 0.0;
};

// Measures a pose recording (for the check below and for reports).
PoseQuality MeasurePoseQuality(const std::vector<Rigid3>& poses);

// Throws InputError, saying what was measured and what is needed, when a
// recording has too few frames, too little rotation or too little motion
// for pivot calibration (or the thresholds are invalid). A threshold of
// zero disables its check.
void CheckPoseQuality(const PoseQuality& measured,
                      const PoseQualityOptions& thresholds = {});

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_POSE_QUALITY_H_
