#ifndef CISCAL_SOLVERS_PIVOT_ESTIMATE_H_
#define CISCAL_SOLVERS_PIVOT_ESTIMATE_H_

#include <string>
#include <vector>

#include "core/point_cloud.h"
#include "solvers/pivot_algebraic.h"
#include "solvers/point_uncertainty.h"
#include "solvers/refine_options.h"
#include "solvers/registration.h"

namespace ciscal {

// A pivot calibration with its uncertainty, filled the same way by every
// method so that they can be compared side by side.
struct PivotEstimate {
  // tip (probe coordinates), post (tracker coordinates), rotation spread and
  // the model's per-frame residuals: |F_k tip - post| for the algebraic and
  // pose models; for the marker model, where F_k tip = post holds by
  // construction, the RMS over the frame's markers of
  // |G_kj - (R_k (g_j - tip) + post)|. rms_mm and max_mm summarise them.
  PivotResult pivot;
  PointUncertainty tip;
  PointUncertainty post;
  // Standard deviation (mm) of one residual component: of F_k tip - post for
  // the algebraic and pose models, of a marker coordinate for the marker
  // model. Given (RefineOptions::noise_sigma_mm) or estimated.
  double noise_sigma_mm = 0.0;
  bool noise_estimated = true;
  // Frames whose robust weight fell below kRejectedWeight, ascending.
  std::vector<int> rejected_frames;
  SolverStats solver;  // zero iterations for the closed form
  // The probe's marker geometry g_j and per-frame poses F_k the estimate
  // used (Horn's for the closed form and the pose model, refined for the
  // marker model).
  PointCloud geometry;
  std::vector<Rigid3> poses;
};

// The pivot calibration methods, selectable by name in the apps.
enum class PivotMethod {
  kAlgebraic,  // closed form: SolvePivotAlgebraic + its covariance
  kPose,       // RefinePivotPoses from the closed form
  kMarkers,    // RefinePivotJoint from the closed form
};

// "algebraic", "pose" or "markers"; throws InputError listing them otherwise.
PivotMethod ParsePivotMethod(const std::string& name);
const char* PivotMethodName(PivotMethod method);

// The whole chain from raw marker frames: per-frame poses by `registration`
// (EstimateProbePoses, the PA1 probe frame), the algebraic pivot, then the
// chosen refinement. `refine` is ignored by kAlgebraic except for
// noise_sigma_mm. Throws InputError on unusable input (too few frames, too
// little rotation, bad loss options).
PivotEstimate EstimatePivot(
    const std::vector<PointCloud>& frames, PivotMethod method,
    const RefineOptions& refine = {}, const PivotOptions& pivot = {},
    RegistrationMethod registration = RegistrationMethod::kHorn);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_PIVOT_ESTIMATE_H_
