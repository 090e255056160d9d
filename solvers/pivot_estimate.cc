#include "solvers/pivot_estimate.h"

#include "core/error.h"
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

PivotEstimate EstimatePivot(const std::vector<PointCloud>& frames,
                            PivotMethod method, const RefineOptions& refine,
                            const PivotOptions& pivot,
                            RegistrationMethod registration) {
  // Bad loss options are reported before any work is done.
  if (method != PivotMethod::kAlgebraic) MakeLoss(refine.loss);
  const ProbePoses probe = EstimateProbePoses(frames, registration);
  const PivotResult algebraic = SolvePivotAlgebraic(probe.poses, pivot);
  if (method == PivotMethod::kMarkers) {
    return RefinePivotJoint(frames, probe, algebraic, refine);
  }
  PivotEstimate estimate =
      method == PivotMethod::kPose
          ? RefinePivotPoses(probe.poses, algebraic, refine)
          : AlgebraicPivotUncertainty(probe.poses, algebraic,
                                      refine.noise_sigma_mm);
  estimate.geometry = probe.geometry;
  estimate.poses = probe.poses;
  return estimate;
}

}  // namespace ciscal
