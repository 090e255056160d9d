#ifndef CISCAL_PA1_PA1_PIPELINE_H_
#define CISCAL_PA1_PA1_PIPELINE_H_

#include <optional>
#include <vector>

#include "ciscal/core/pa1_io.h"
#include "ciscal/pa1/pa1_input.h"
#include "ciscal/solvers/distortion/distortion_correction.h"
#include "ciscal/solvers/distortion/distortion_fit.h"
#include "ciscal/solvers/pivot/pivot_algebraic.h"
#include "ciscal/solvers/registration/registration.h"

namespace ciscal {

// The PA1 pipeline (spec: shared/docs/pa1-formats.md) and its EM distortion
// correction. Every program that computes a PA1 result or a corrected EM
// pivot goes through RunPa1 or, for the corrected markers alone,
// CorrectEmPivot.

// Distortion calibration: per frame, C_expected = F_D^-1 F_A c_i with F_D
// registering d onto D and F_A registering a onto A.
std::vector<PointCloud> ComputeCExpected(const CalBody& calbody,
                                         const std::vector<CalFrame>& frames,
                                         RegistrationMethod method);

// The optical probe's markers H_j mapped into EM base coordinates with
// F_D[k]^-1, F_D[k] registering the calbody's d onto that frame's D.
std::vector<PointCloud> OpticalProbeInEmBase(
    const CalBody& calbody, const std::vector<OptFrame>& frames,
    RegistrationMethod method);

// Per-frame poses from the markers, then the algebraic pivot.
PivotResult CalibrateMarkerPivot(const std::vector<PointCloud>& frames,
                                 RegistrationMethod method,
                                 const PivotOptions& options = {});

// FitDistortion on a PA1 calibration: measured C of each calreadings frame
// against C_expected = F_D^-1 F_A c (ComputeCExpected).
DistortionFit FitDistortionFromCalibration(
    const CalBody& calbody, const std::vector<CalFrame>& frames,
    RegistrationMethod method, const DistortionOptions& options = {});

// An EM distortion correction fitted on the calibration frames and applied
// to the EM pivot markers.
struct EmCorrection {
  DistortionFit fit;
  // The corrected markers, with how many of them lie outside the fitted box
  // (where the correction extrapolates) and how far.
  CorrectedFrames empivot;
};

// FitDistortionFromCalibration, then CorrectDistortion of `empivot_frames`.
EmCorrection CorrectEmPivot(const CalBody& calbody,
                            const std::vector<CalFrame>& calreadings,
                            const std::vector<PointCloud>& empivot_frames,
                            RegistrationMethod method,
                            const DistortionOptions& options = {});

struct Pa1Options {
  RegistrationMethod registration = RegistrationMethod::kHorn;
  PivotOptions pivot;  // both pivot calibrations
  // Set: the EM pivot is calibrated again on markers corrected for field
  // distortion (CorrectEmPivot), and that post is the one output1 holds.
  std::optional<DistortionOptions> distortion;

  // Throws InputError naming the bad option; RunPa1 calls it.
  void Validate() const;
};

struct Pa1Result {
  // What <name>-output1.txt holds; em_post is the corrected post when
  // Pa1Options::distortion is set.
  Output1 output;
  PivotResult em_pivot;   // EM tracker coordinates, markers as measured
  PivotResult opt_pivot;  // EM base coordinates
  // Only with Pa1Options::distortion: the fit, the corrected markers with the
  // extrapolation counts, and the EM pivot calibrated on them.
  std::optional<EmCorrection> distortion;
  std::optional<PivotResult> corrected_em_pivot;
};

// C_expected, the EM pivot, the optical pivot and, when asked, the
// distortion-corrected EM pivot. Throws InputError (with the frame and stage
// it arose in) on degenerate data, too little rotation or, with the
// correction, too few calibration frames or points.
Pa1Result RunPa1(const Pa1Input& input, const Pa1Options& options = {});

}  // namespace ciscal

#endif  // CISCAL_PA1_PA1_PIPELINE_H_
