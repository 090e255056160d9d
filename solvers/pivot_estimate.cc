#include "solvers/pivot_estimate.h"

#include "core/error.h"
#include "solvers/marker_conditioning.h"
#include "solvers/pivot_algebraic_uncertainty.h"
#include "solvers/pivot_joint.h"
#include "solvers/pivot_pose_refine.h"
#include "solvers/probe_poses.h"

namespace ciscal {

PivotMethod ParsePivotMethod(const std::string& name) {
  for (PivotMethod method :
       {PivotMethod::kAlgebraic, PivotMethod::kPose, PivotMethod::kMarkers}) {
    if (name == PivotMethodName(method)) return method;
  }
  throw InputError("unknown pivot method '" + name +
                   "'; valid methods: algebraic, pose, markers");
}

const char* PivotMethodName(PivotMethod method) {
  switch (method) {
    case PivotMethod::kAlgebraic:
      return "algebraic";
    case PivotMethod::kPose:
      return "pose";
    case PivotMethod::kMarkers:
      return "markers";
  }
  return "unknown";
}

PivotEstimate EstimatePivotFromPoses(const std::vector<Rigid3>& poses,
                                     PivotMethod method,
                                     const RefineOptions& refine,
                                     const PivotOptions& pivot) {
  if (method == PivotMethod::kMarkers) {
    throw InputError(
        "the marker model needs the raw marker positions; a pose recording "
        "allows the algebraic and pose models");
  }
  // Bad loss options are reported before any work is done.
  if (method == PivotMethod::kPose) MakeLoss(refine.loss);
  const PivotResult algebraic = SolvePivotAlgebraic(poses, pivot);
  PivotEstimate estimate =
      method == PivotMethod::kPose
          ? RefinePivotPoses(poses, algebraic, refine)
          : AlgebraicPivotUncertainty(poses, algebraic, refine.noise_sigma_mm);
  estimate.poses = poses;
  return estimate;
}

PivotEstimate EstimatePivot(const std::vector<PointCloud>& frames,
                            PivotMethod method, const RefineOptions& refine,
                            const PivotOptions& pivot,
                            RegistrationMethod registration) {
  if (method != PivotMethod::kAlgebraic) MakeLoss(refine.loss);
  const ProbePoses probe = EstimateProbePoses(frames, registration);
  if (method == PivotMethod::kMarkers) {
    return RefinePivotJoint(frames, probe,
                            SolvePivotAlgebraic(probe.poses, pivot), refine);
  }
  // The per-frame pose fits must be well determined for the pose-level
  // methods; the marker model fixes each rotation by the pivot instead.
  CheckPoseMethodConditioning(MeasureMarkerConditioning(frames, probe));
  PivotEstimate estimate =
      EstimatePivotFromPoses(probe.poses, method, refine, pivot);
  estimate.geometry = probe.geometry;
  return estimate;
}

}  // namespace ciscal
