#include "solvers/pivot_methods.h"

#include <iterator>

#include "core/error.h"
#include "solvers/pivot_algebraic.h"
#include "solvers/pivot_algebraic_uncertainty.h"
#include "solvers/pivot_joint.h"
#include "solvers/pivot_pose_refine.h"
#include "solvers/pivot_sphere.h"
#include "solvers/probe_geometry_average.h"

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

PivotEstimate RunPoseRefine(const PivotData& data,
                            const PivotCalibrationOptions& options) {
  const std::vector<Rigid3>& poses = data.probe.poses;
  return RefinePivotPoses(poses, SolvePivotAlgebraic(poses, options.pivot),
                          options.refine);
}

PivotEstimate RunJoint(const PivotData& data,
                       const PivotCalibrationOptions& options) {
  return RefinePivotJoint(data.frames, data.probe,
                          SolvePivotAlgebraic(data.probe.poses, options.pivot),
                          options.refine);
}

using Kind = PivotInputKind;

// The registry: one line per method.
// clang-format off
constexpr PivotMethodInfo kPivotMethods[] = {
  // id, label, row name, description, needs, takes loss, bench name, bench loss scale (mm), run
  {"algebraic", "{registration}", "{registration} (closed form)", "closed form ({Registration} per frame, algebraic least-squares pivot)", Kind::kPoses, false, "algebraic_first_frame", 0.0, RunAlgebraic},
  {"averaged", "averaged", "averaged", "closed form on the marker geometry averaged over all frames (generalised Procrustes, {Registration}), algebraic pivot", Kind::kMarkers, false, "algebraic_averaged", 0.0, RunAveraged},
  {"sphere", "sphere", "sphere", "one sphere centre fitted to every marker's trajectory, least squares", Kind::kMarkers, false, "sphere", 0.0, RunSphere},
  {"pose", "ceres", "pose", "Ceres pose model sum_k rho(|F_k tip - post|^2), loss {loss}", Kind::kPoses, true, "ceres_pose", 3.0, RunPoseRefine},
  {"markers", "ceres", "markers", "Ceres joint marker model (maximum likelihood), loss {loss}", Kind::kMarkers, true, "ceres_joint", 1.5, RunJoint},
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
  return text;
}

PivotEstimate Run(const PivotMethodInfo& method, const PivotData& data,
                  const PivotCalibrationOptions& options) {
  PivotEstimate estimate = method.run(data, options);
  if (estimate.geometry.size() == 0) estimate.geometry = data.probe.geometry;
  if (estimate.poses.empty()) estimate.poses = data.probe.poses;
  return estimate;
}

}  // namespace

const std::vector<PivotMethodInfo>& PivotMethods() {
  static const auto* methods = new std::vector<PivotMethodInfo>(
      std::begin(kPivotMethods), std::end(kPivotMethods));
  return *methods;
}

const PivotMethodInfo& FindPivotMethod(const std::string& id) {
  std::string valid;
  for (const PivotMethodInfo& method : kPivotMethods) {
    if (id == method.id) return method;
    valid += (valid.empty() ? "" : ", ") + std::string(method.id);
  }
  throw InputError("unknown pivot method '" + id +
                   "'; valid methods: " + valid);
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
  data.frames = frames;
  return Run(method, data, options);
}

PivotEstimate EstimatePivotFromPoses(const PivotMethodInfo& method,
                                     const std::vector<Rigid3>& poses,
                                     const PivotCalibrationOptions& options) {
  options.Validate();
  if (method.needs == PivotInputKind::kMarkers) {
    std::string allowed;
    for (const PivotMethodInfo& other : kPivotMethods) {
      if (other.needs == PivotInputKind::kPoses) {
        allowed += (allowed.empty() ? "" : ", ") + std::string(other.id);
      }
    }
    throw InputError(std::string("the method '") + method.id +
                     "' needs the raw marker positions; a pose recording "
                     "allows " +
                     allowed);
  }
  PivotData data;
  data.probe.poses = poses;
  return Run(method, data, options);
}

}  // namespace ciscal
