#include "bench/bench_methods.h"

#include <algorithm>

#include "core/error.h"
#include "solvers/horn_registration.h"
#include "solvers/pivot_algebraic.h"
#include "solvers/pivot_joint.h"
#include "solvers/pivot_pose_refine.h"
#include "solvers/pivot_sphere.h"
#include "solvers/probe_geometry_average.h"
#include "solvers/probe_poses.h"
#include "solvers/robust_loss.h"

namespace ciscal {
namespace {

constexpr RegistrationMethod kRegistration = RegistrationMethod::kHorn;
// Robust loss scales, fixed for the whole sweep (the values of the ceres
// branch's pivot_accuracy study): the pose model's |F_k tip - post| and the
// joint model's RMS marker distance per frame at which a frame starts to be
// down-weighted. Slips are 5-20 mm, noise at most about 1 mm.
constexpr double kPoseLossScaleMm = 3.0;
constexpr double kJointLossScaleMm = 1.5;

MethodEstimate AlgebraicOn(const ProbePoses& probe) {
  const PivotResult pivot = SolvePivotAlgebraic(probe.poses);
  return {probe.geometry, pivot.tip, pivot.post};
}

RefineOptions Refine(const std::string& loss, double scale_mm) {
  RefineOptions options;
  options.loss.name = loss;
  options.loss.scale_mm = scale_mm;
  // The harness compares estimates only; covariances would triple the time.
  options.compute_covariance = false;
  return options;
}

std::vector<BenchMethod> MakeMethods() {
  std::vector<BenchMethod> methods = {
      // The PA1 report's method: first-frame geometry, Horn per frame,
      // algebraic pivot (what CalibrateMarkerPivot computes).
      {"algebraic_first_frame",
       [](const std::vector<PointCloud>& frames) {
         return AlgebraicOn(EstimateProbePoses(frames, kRegistration));
       }},
      {"algebraic_averaged",
       [](const std::vector<PointCloud>& frames) {
         return AlgebraicOn(
             EstimateProbePosesAveraged(frames, kRegistration).probe);
       }},
      {"sphere",
       [](const std::vector<PointCloud>& frames) {
         const ProbePoses probe = EstimateProbePoses(frames, kRegistration);
         const PivotResult pivot = SolvePivotSphere(frames, probe.poses);
         return MethodEstimate{probe.geometry, pivot.tip, pivot.post};
       }},
  };
  // The Ceres refinements from the first-frame closed form, with each loss.
  for (const std::string& loss : ValidLossNames()) {
    methods.push_back(
        {"ceres_pose_" + loss, [loss](const std::vector<PointCloud>& frames) {
           const ProbePoses probe = EstimateProbePoses(frames, kRegistration);
           const PivotEstimate refined =
               RefinePivotPoses(probe.poses, SolvePivotAlgebraic(probe.poses),
                                Refine(loss, kPoseLossScaleMm));
           return MethodEstimate{probe.geometry, refined.pivot.tip,
                                 refined.pivot.post};
         }});
  }
  for (const std::string& loss : ValidLossNames()) {
    methods.push_back(
        {"ceres_joint_" + loss, [loss](const std::vector<PointCloud>& frames) {
           const ProbePoses probe = EstimateProbePoses(frames, kRegistration);
           const PivotEstimate refined =
               RefinePivotJoint(frames, probe, SolvePivotAlgebraic(probe.poses),
                                Refine(loss, kJointLossScaleMm));
           return MethodEstimate{refined.geometry, refined.pivot.tip,
                                 refined.pivot.post};
         }});
  }
  return methods;
}

}  // namespace

const std::vector<BenchMethod>& AllBenchMethods() {
  static const std::vector<BenchMethod> methods = MakeMethods();
  return methods;
}

std::vector<BenchMethod> SelectBenchMethods(const std::string& names) {
  const std::vector<BenchMethod>& all = AllBenchMethods();
  if (names == "all") return all;
  std::vector<BenchMethod> selected;
  size_t start = 0;
  while (start <= names.size()) {
    const size_t end = std::min(names.find(',', start), names.size());
    const std::string name = names.substr(start, end - start);
    const auto it = std::find_if(all.begin(), all.end(),
                                 [&](const auto& m) { return m.name == name; });
    if (it == all.end()) {
      std::string valid = "all";
      for (const BenchMethod& method : all) valid += ", " + method.name;
      throw InputError("unknown pivot method '" + name + "'; valid: " + valid);
    }
    selected.push_back(*it);
    start = end + 1;
  }
  return selected;
}

double TipError(const MethodEstimate& estimate, const PointCloud& true_geometry,
                const Vec3& true_tip) {
  const Rigid3 to_true = RegisterHorn(estimate.geometry, true_geometry);
  return (to_true * estimate.tip - true_tip).norm();
}

}  // namespace ciscal
