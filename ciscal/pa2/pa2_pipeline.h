#ifndef CISCAL_PA2_PA2_PIPELINE_H_
#define CISCAL_PA2_PA2_PIPELINE_H_

#include <optional>
#include <string>
#include <vector>

#include "ciscal/core/pa1_io.h"
#include "ciscal/pa1/pa1_input.h"
#include "ciscal/pa1/pa1_pipeline.h"
#include "ciscal/solvers/distortion/distortion_fit.h"
#include "ciscal/solvers/methods/pivot_methods.h"
#include "ciscal/solvers/registration/registration.h"

namespace ciscal {

// The input files of a PA2 data set: PA1's four, and the CT fiducials, the
// EM fiducial frames and the navigation frames
// (spec: shared/docs/pa2-formats.md).
struct Pa2Input {
  Pa1Input pa1;
  PointCloud ct_fiducials;               // b_j, CT coordinates
  std::vector<PointCloud> em_fiducials;  // frame j: tip on fiducial j
  std::vector<PointCloud> em_nav;        // navigation frames
};

// Reads <root>-{calbody,calreadings,empivot,optpivot,ct-fiducials,
// em-fiducialss,EM-nav}.txt and checks that their counts agree.
Pa2Input ReadPa2Input(const std::string& file_root);

// The distortion candidates PA2 tries by default.
DistortionOptions DefaultPa2Distortion();

struct Pa2Options {
  // Registration, pivot checks and the refinement's loss, as every pivot
  // method takes them.
  PivotCalibrationOptions calibration;
  // The EM pivot calibration on the corrected pivot markers: a registry id
  // (ciscal/solvers/methods/pivot_methods.h). The joint marker model
  // ("markers") also estimates the probe's marker geometry from every pivot
  // frame, which then registers the fiducial and navigation frames.
  std::string pivot_method = "markers";
  // The distortion model's candidates; nullopt: no correction (the identity).
  // Both directions are tried (see BernsteinDistortion), degrees 1 to 6.
  std::optional<DistortionOptions> distortion = DefaultPa2Distortion();
  // With a correction, the pivot is calibrated from the frames whose markers
  // all lie inside the model's box, where it was fitted (a polynomial bends
  // away fast outside), when at least this many such frames remain; from
  // every frame otherwise.
  int min_pivot_frames_inside = 6;

  // Throws InputError naming the bad option.
  void Validate() const;
};

// The course's recipe on `base`: the correction model up to degree 5, the
// closed-form pivot on every frame (the baseline compare_app and the PA2
// benchmark measure the other methods against).
Pa2Options CourseRecipeOptions(const Pa2Options& base);

// The navigation chain after the distortion fit, on corrected markers.
struct Pa2Navigation {
  PivotEstimate em_pivot;      // tip (probe frame), post, marker geometry
  PointCloud fiducials_in_em;  // the tip on each fiducial, EM tracker
  Rigid3 em_to_ct = Rigid3::Identity();  // F_reg
  double fre_rms_mm = 0.0;  // |F_reg f_j - b_j| RMS over the fiducials
  PointCloud tips_in_em;    // the tip per navigation frame, EM tracker
  PointCloud tips_in_ct;    // output2
};

// With the probe calibrated (`em_pivot`: tip and marker geometry): the tip on
// each fiducial frame, F_reg from those onto `ct_fiducials`, and each
// navigation frame's tip mapped into CT. Frames are corrected with `model`.
Pa2Navigation NavigateWithProbe(const BernsteinDistortion& model,
                                const PivotEstimate& em_pivot,
                                const std::vector<PointCloud>& fiducial_frames,
                                const PointCloud& ct_fiducials,
                                const std::vector<PointCloud>& nav_frames,
                                RegistrationMethod method);

// The EM pivot on the corrected `pivot_frames` (options.pivot_method), then
// NavigateWithProbe.
Pa2Navigation NavigateInCt(const BernsteinDistortion& model,
                           const std::vector<PointCloud>& pivot_frames,
                           const std::vector<PointCloud>& fiducial_frames,
                           const PointCloud& ct_fiducials,
                           const std::vector<PointCloud>& nav_frames,
                           const Pa2Options& options);

// Everything RunPa2 computed.
struct Pa2Result {
  // C_expected and the optical post as PA1 computes them; the EM post is
  // the distortion-corrected one of the navigation's pivot.
  Output1 output1;
  PivotResult opt_pivot;     // EM base coordinates
  DistortionFit distortion;  // degree 0: no correction
  Pa2Navigation navigation;
  // The EM pivot frames the pivot used (0-based), all unless some lie
  // outside the distortion model's box.
  std::vector<int> pivot_frames;
  // Probe markers (pivot frames used, fiducial, navigation frames) outside the
  // distortion model's box, where it extrapolates, and how far at most.
  int markers_outside = 0;
  int markers_total = 0;
  double max_outside_mm = 0.0;
};

// The PA2 computation: RunPa1 with the distortion correction (fitted on
// every calibration frame, model chosen by cross-validation), then
// NavigateInCt with that correction.
Pa2Result RunPa2(const Pa2Input& input, const Pa2Options& options = {});

// The tip, tracker coordinates, of one (corrected) probe frame:
// F = registration of `geometry` onto `markers`, tip_in_tracker = F tip.
// The largest distance of a marker of `frame` from the model's box (0:
// all inside).
double MaxOutside(const BernsteinDistortion& model, const PointCloud& frame);

// `frames` corrected with `model`.
std::vector<PointCloud> CorrectFrames(const BernsteinDistortion& model,
                                      const std::vector<PointCloud>& frames);

Vec3 ProbeTipInTracker(const PointCloud& geometry, const Vec3& tip,
                       const PointCloud& markers, RegistrationMethod method);

}  // namespace ciscal

#endif  // CISCAL_PA2_PA2_PIPELINE_H_
