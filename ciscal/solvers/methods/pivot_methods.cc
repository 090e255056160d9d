#include "ciscal/solvers/methods/pivot_methods.h"

#include <iterator>

#include "ciscal/core/error.h"
#include "ciscal/core/string_util.h"
#include "ciscal/solvers/estimators/pivot_joint.h"
#include "ciscal/solvers/estimators/pivot_plus_rule.h"
#include "ciscal/solvers/estimators/pivot_pose_refine.h"
#include "ciscal/solvers/estimators/pivot_robust.h"
#include "ciscal/solvers/pivot/marker_conditioning.h"
#include "ciscal/solvers/pivot/pivot_algebraic.h"
#include "ciscal/solvers/pivot/pivot_sphere.h"
#include "ciscal/solvers/pivot/probe_geometry_average.h"
#include "ciscal/solvers/uncertainty/pivot_algebraic_uncertainty.h"
#include "ciscal/solvers/uncertainty/pivot_honest_uncertainty.h"

namespace ciscal {
namespace {

// How each method of the table runs. A new method brings its own function
// of this signature in its own files instead.

PivotEstimate RunAlgebraic(const PivotData& data,
                           const PivotCalibrationOptions& options) {
  const std::vector<Rigid3>& poses = data.probe.poses;
  return AlgebraicPivotUncertainty(poses,
                                   SolvePivotAlgebraic(poses, options.pivot),
                                   options.refine.noise_sigma_mm);
}

PivotEstimate RunAveraged(const PivotData& data,
                          const PivotCalibrationOptions& options) {
  PivotData averaged = data;
  averaged.probe =
      EstimateProbePosesAveraged(data.frames, options.registration).probe;
  PivotEstimate estimate = RunAlgebraic(averaged, options);
  estimate.geometry = averaged.probe.geometry;
  estimate.poses = averaged.probe.poses;
  return estimate;
}

PivotEstimate RunSphere(const PivotData& data,
                        const PivotCalibrationOptions& options) {
  PivotEstimate estimate;
  estimate.pivot =
      SolvePivotSphere(data.frames, data.probe.poses, options.pivot);
  estimate.solver.usable = true;
  return estimate;
}

using Kind = PivotInputKind;

// The registry: one line per method.
// clang-format off
constexpr PivotMethodInfo kPivotMethods[] = {
  // id, label, row name, description, needs, takes loss, bench name, bench loss scale (mm), run
  {"algebraic", "{registration}", "{registration} (closed form)", "closed form ({Registration} per frame, algebraic least-squares pivot)", Kind::kPoses, false, "algebraic_first_frame", 0.0, RunAlgebraic},
  {"averaged", "averaged", "averaged", "closed form on the marker geometry averaged over all frames (generalised Procrustes, {Registration}), algebraic pivot", Kind::kMarkers, false, "algebraic_averaged", 0.0, RunAveraged},
  {"sphere", "sphere", "sphere", "one sphere centre fitted to every marker's trajectory, least squares", Kind::kMarkers, false, "sphere", 0.0, RunSphere},
  {"pose", "ceres", "pose", "Ceres pose model sum_k rho(|F_k tip - post|^2), loss {loss}", Kind::kPoses, true, "ceres_pose", 3.0, RunPoseModel},
  {"markers", "ceres", "markers", "Ceres joint marker model (maximum likelihood), loss {loss}", Kind::kMarkers, true, "ceres_joint", 1.5, RunMarkerModel},
  {"robust_pose", "robust", "robust pose", "consensus start (LO-MSAC over frames, seed {seed}), then the Ceres pose model weighted by its residual's covariance in the tool frame, loss {loss}", Kind::kPoses, true, "robust_pose", 3.0, RunRobustPoseModel},
  {"robust_markers", "robust", "robust markers", "consensus start (LO-MSAC over frames, seed {seed}), then the Ceres joint marker model, loss {loss}", Kind::kMarkers, true, "robust_joint", 1.5, RunRobustMarkerModel},
  {"plus_rule", "plus_rule", "plus_rule", "PLUS's rule: algebraic least squares, equation rows 3 sigma from the mean residual dropped until none are", Kind::kPoses, false, "plus_rule", 0.0, PlusRulePivotMethod},
};
// clang-format on

std::string Fill(std::string text, const PivotCalibrationOptions& options) {
  const auto replace = [&text](const std::string& key,
                               const std::string& value) {
    for (size_t at = text.find(key); at != std::string::npos;
         at = text.find(key, at + value.size())) {
      text.replace(at, key.size(), value);
    }
  };
  // {registration} as the flag spells it, {Registration} as a name.
  const bool svd = options.registration == RegistrationMethod::kSvd;
  replace("{registration}", svd ? "svd" : "horn");
  replace("{Registration}", svd ? "SVD" : "Horn");
  replace("{loss}", LossTypeToString(options.refine.loss.type));
  replace("{seed}", std::to_string(options.robust.seed));
  return text;
}

PivotEstimate Run(const PivotMethodInfo& method, const PivotData& data,
                  const PivotCalibrationOptions& options) {
  PivotEstimate estimate = method.run(data, options);
  if (estimate.geometry.size() == 0) estimate.geometry = data.probe.geometry;
  if (estimate.poses.empty()) estimate.poses = data.probe.poses;
  // Every method's headline uncertainty, the same way: the marker model's
  // profiled sandwich for marker residuals, otherwise the pose model's at
  // the method's solution with the loss it used.
  const bool markers = estimate.residual == PivotResidual::kMarkerDistance;
  // The robust methods report the loss as used, with the scale they chose.
  const LossOptions loss = estimate.robust.used ? estimate.robust.loss
                           : method.takes_loss  ? options.refine.loss
                                                : LossOptions{};
  estimate.honest = EstimateHonestUncertainty(estimate, markers, data.frames,
                                              loss, options.tracker);
  return estimate;
}

}  // namespace

const std::vector<PivotMethodInfo>& PivotMethods() {
  static const auto* methods = new std::vector<PivotMethodInfo>(
      std::begin(kPivotMethods), std::end(kPivotMethods));
  return *methods;
}

const PivotMethodInfo& FindPivotMethod(const std::string& id) {
  std::vector<std::string> valid;
  for (const PivotMethodInfo& method : kPivotMethods) {
    if (id == method.id) return method;
    valid.push_back(method.id);
  }
  throw InputError("unknown pivot method '" + id +
                   "'; valid methods: " + Join(valid));
}

std::string PivotMethodLabel(const PivotMethodInfo& method,
                             const PivotCalibrationOptions& options) {
  return Fill(method.label, options);
}

std::string PivotMethodRowName(const PivotMethodInfo& method,
                               const PivotCalibrationOptions& options) {
  const std::string name = Fill(method.row_name, options);
  if (!method.takes_loss) return name;
  return name + " " + LossTypeToString(options.refine.loss.type);
}

std::string DescribePivotMethod(const PivotMethodInfo& method,
                                const PivotCalibrationOptions& options) {
  return Fill(method.description, options);
}

PivotEstimate EstimatePivot(const PivotMethodInfo& method,
                            const std::vector<PointCloud>& frames,
                            const PivotCalibrationOptions& options) {
  options.Validate();
  PivotData data;
  data.probe = EstimateProbePoses(frames, options.registration);
  // The pose-level methods need each frame's pose fit to be well determined;
  // the marker-level ones fix each rotation by the pivot instead.
  if (method.needs == PivotInputKind::kPoses) {
    CheckPoseMethodConditioning(MeasureMarkerConditioning(frames, data.probe));
  }
  data.frames = frames;
  return Run(method, data, options);
}

PivotEstimate EstimatePivotFromPoses(const PivotMethodInfo& method,
                                     const std::vector<Rigid3>& poses,
                                     const PivotCalibrationOptions& options) {
  options.Validate();
  if (method.needs == PivotInputKind::kMarkers) {
    std::vector<std::string> allowed;
    for (const PivotMethodInfo& other : kPivotMethods) {
      if (other.needs == PivotInputKind::kPoses) allowed.push_back(other.id);
    }
    throw InputError(std::string("the method '") + method.id +
                     "' needs the raw marker positions; a pose recording "
                     "allows " +
                     Join(allowed));
  }
  PivotData data;
  data.probe.poses = poses;
  return Run(method, data, options);
}

}  // namespace ciscal
