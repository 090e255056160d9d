#include "bench/bench_methods.h"

#include "core/error.h"
#include "solvers/horn_registration.h"
#include "solvers/pivot_algebraic.h"
#include "solvers/pivot_sphere.h"
#include "solvers/probe_geometry_average.h"
#include "solvers/probe_poses.h"

namespace ciscal {
namespace {

constexpr RegistrationMethod kRegistration = RegistrationMethod::kHorn;

MethodEstimate AlgebraicOn(const ProbePoses& probe) {
  const PivotResult pivot = SolvePivotAlgebraic(probe.poses);
  return {probe.geometry, pivot.tip, pivot.post};
}

std::vector<BenchMethod> MakeMethods() {
  return {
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
