#include "apps/pivot_input.h"

#include <gflags/gflags.h>

#include <fstream>

#include "core/error.h"
#include "core/pa1_io.h"
#include "solvers/pa1_pipeline.h"

DEFINE_string(empivot, "", "EM pivot recording (PA1 empivot format).");
DEFINE_string(optpivot, "",
              "Optical pivot recording (PA1 optpivot format); needs "
              "--calbody. The post is reported in EM base coordinates.");
DEFINE_string(calbody, "",
              "Calibration body (PA1 calbody format) whose EM base markers "
              "d_i define the EM base frame for --optpivot.");
DEFINE_string(registration, "horn",
              "Per-frame point-set registration: horn or svd.");
DEFINE_string(loss, "trivial",
              "Robust loss of the Ceres refinement: trivial, huber, softl1, "
              "cauchy, arctan, tolerant, tukey.");
DEFINE_double(loss_scale, 1.0,
              "Loss scale in mm: the residual at which the loss departs from "
              "least squares (pose model: |F_k tip - post|; marker model: a "
              "frame's RMS marker distance).");
DEFINE_double(loss_scale2, 1.0, "Second scale (mm) of the tolerant loss.");
DEFINE_double(noise_sigma, 0.0,
              "Noise standard deviation in mm used for the uncertainty; 0 "
              "estimates it from the residuals.");
DEFINE_int32(max_iterations, 100, "Iteration limit of the Ceres solver.");
DEFINE_double(min_rotation_deg, 15.0,
              "Smallest rotation spread (largest angle between two frames' "
              "orientations) a pivot recording must show.");

namespace ciscal {

RegistrationMethod RegistrationFromFlags() {
  return ParseRegistrationMethod(FLAGS_registration);
}

RefineOptions RefineOptionsFromFlags() {
  RefineOptions options;
  options.loss.name = FLAGS_loss;
  options.loss.scale_mm = FLAGS_loss_scale;
  options.loss.scale2_mm = FLAGS_loss_scale2;
  options.noise_sigma_mm = FLAGS_noise_sigma;
  options.max_iterations = FLAGS_max_iterations;
  if (FLAGS_noise_sigma < 0.0) {
    throw InputError("--noise_sigma must be >= 0 (0 estimates it)");
  }
  if (FLAGS_max_iterations < 1)
    throw InputError("--max_iterations must be >= 1");
  MakeLoss(options.loss);  // validates the name and scales
  return options;
}

PivotOptions PivotOptionsFromFlags() {
  PivotOptions options;
  options.min_rotation_deg = FLAGS_min_rotation_deg;
  return options;
}

PivotInput PivotInputFromFlags(RegistrationMethod registration) {
  const bool em = !FLAGS_empivot.empty();
  const bool opt = !FLAGS_optpivot.empty();
  if (em == opt) {
    throw InputError(
        "give exactly one recording: --empivot=FILE, or --optpivot=FILE "
        "with --calbody=FILE");
  }
  PivotInput input;
  if (em) {
    input.label = "EM probe";
    input.source = FLAGS_empivot;
    input.frames = ReadEmPivot(FLAGS_empivot).frames;
    return input;
  }
  if (FLAGS_calbody.empty()) {
    throw InputError("--optpivot needs --calbody=FILE (the EM base markers)");
  }
  input.label = "optical probe";
  input.source = FLAGS_optpivot + " with " + FLAGS_calbody;
  input.frames = OpticalProbeInEmBase(
      ReadCalBody(FLAGS_calbody), ReadOptPivot(FLAGS_optpivot), registration);
  return input;
}

std::vector<PivotInput> PivotInputsFromFileRoot(
    const std::string& root, RegistrationMethod registration) {
  const Pa1Input data = ReadPa1Input(root);
  std::vector<PivotInput> inputs(2);
  inputs[0].label = "EM probe";
  inputs[0].source = root + "-empivot.txt";
  inputs[0].frames = data.empivot.frames;
  inputs[1].label = "optical probe";
  inputs[1].source = root + "-optpivot.txt";
  inputs[1].frames =
      OpticalProbeInEmBase(data.calbody, data.optpivot, registration);
  const std::string auxiliary = root + "-auxilliary1.txt";
  if (std::ifstream(auxiliary).good()) {
    const Auxiliary truth = ReadAuxiliary(auxiliary);
    inputs[0].true_post = truth.em_post_actual;
    inputs[1].true_post = truth.opt_post_actual;
  }
  return inputs;
}

}  // namespace ciscal
