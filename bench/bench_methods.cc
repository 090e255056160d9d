#include "bench/bench_methods.h"

#include <algorithm>

#include "ciscal/core/error.h"
#include "ciscal/solvers/methods/pivot_methods.h"
#include "ciscal/solvers/registration/horn_registration.h"

namespace ciscal {
namespace {

// Every method of the registry (ciscal/solvers/methods/pivot_methods.h) from
// Horn's first-frame poses; the Ceres ones with each loss at the registry's
// fixed bench scale. Covariances are not computed: the harness compares
// estimates only, and they would triple the time.
std::vector<BenchMethod> MakeMethods() {
  std::vector<BenchMethod> methods;
  for (const PivotMethodInfo& info : PivotMethods()) {
    const auto add = [&](const std::string& name,
                         const PivotCalibrationOptions& options) {
      const PivotMethodInfo* method = &info;
      methods.push_back(
          {name, [method, options](const std::vector<PointCloud>& frames) {
             const PivotEstimate estimate =
                 EstimatePivot(*method, frames, options);
             return MethodEstimate{estimate.geometry, estimate.pivot.tip,
                                   estimate.pivot.post};
           }});
    };
    PivotCalibrationOptions options;
    options.registration = RegistrationMethod::kHorn;
    options.refine.compute_covariance = false;
    if (!info.takes_loss) {
      add(info.bench_name, options);
      continue;
    }
    for (LossType loss : AllLossTypes()) {
      options.refine.loss = {loss, info.bench_loss_scale_mm, 1.0};
      add(std::string(info.bench_name) + "_" + LossTypeToString(loss), options);
    }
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
