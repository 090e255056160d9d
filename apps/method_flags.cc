#include <gflags/gflags.h>

#include "apps/pivot_flags.h"

namespace {
const ciscal::CalibrationOptions kDefaults;
}  // namespace

DEFINE_string(method, kDefaults.method.c_str(),
              "robust: consensus over frames, then the --model below with "
              "the robust --loss at a scale from the data; horn: the closed "
              "form (per-frame registration by --registration, algebraic "
              "pivot); ceres: refines the closed form with the --model "
              "below; or any method id of compare_app's list "
              "(ciscal/solvers/methods/pivot_methods.cc).");
DEFINE_string(model, kDefaults.model.c_str(),
              "Model of --method=robust and ceres, and of --pivots: pose "
              "(sum_k rho(|F_k tip - post|^2) over the per-frame poses) or "
              "markers (joint maximum likelihood over the raw markers). "
              "Default: markers for marker recordings, pose for --poses "
              "(and for --pivots with --tip).");

namespace ciscal {

void MethodFromFlags(CalibrationOptions* options) {
  options->method = FLAGS_method;
  options->model = FLAGS_model;
}

}  // namespace ciscal
