#ifndef CISCAL_SOLVERS_DISTORTION_FIT_H_
#define CISCAL_SOLVERS_DISTORTION_FIT_H_

#include <string>
#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/distortion/bernstein_distortion.h"

namespace ciscal {

struct DistortionOptions {
  int min_degree = 1;
  int max_degree = 5;
  // Ridge weights tried at every degree (see SolveBernsteinDistortion), in
  // any order.
  std::vector<double> ridges = {1e-9, 1e-8, 1e-7, 1e-6, 1e-5,
                                1e-4, 1e-3, 1e-2, 1e-1};
  // The simplest candidate whose cross-validated mean squared error is within
  // this many standard errors of the best one is chosen ("one standard error
  // rule", Hastie, Tibshirani, Friedman, "The Elements of Statistical
  // Learning", 2009, sec. 7.10); 0 takes the minimum.
  double standard_errors = 1.0;
  // The maps tried at every degree (BernsteinDistortion): the correction
  // (the course's model) and, when listed, the field itself, inverted.
  std::vector<DistortionDirection> directions = {
      DistortionDirection::kCorrection};
  int min_frames = 3;  // leave-one-frame-out needs several frames
  // Cross-validation holds out one frame at a time up to this many frames,
  // and beyond them deals the frames round-robin into this many folds (PA2
  // has 125 calibration frames: 125 refits per candidate would cost 12x
  // more for the same choice).
  int max_folds = 10;

  // Throws InputError naming the bad option; FitDistortion calls it.
  void Validate() const;
};

// One (degree, ridge) pair and its cross-validated residual. The
// identity map (no correction) is the candidate of degree 0.
struct DistortionCandidate {
  int degree = 0;
  DistortionDirection direction = DistortionDirection::kCorrection;
  double ridge = 0.0;
  double cv_rms_mm = 0.0;
  double cv_standard_error_mm2 = 0.0;  // of the mean squared error
  int model_index = -1;                // FitDistortion's own bookkeeping
};

struct DistortionFit {
  BernsteinDistortion model;  // refitted on all frames; empty if degree 0
  int degree = 0;             // 0: the identity (no correction) chosen
  double ridge = 0.0;
  int num_coefficients = 0;  // 3 (degree + 1)^3, 0 for the identity
  int num_frames = 0;
  int num_points = 0;
  double uncorrected_rms_mm = 0.0;  // |measured - expected| RMS
  double cv_rms_mm = 0.0;           // chosen candidate, held-out frames
  double fit_rms_mm = 0.0;          // |model(measured) - expected| RMS
  // Every candidate, simplest first: the identity, then by degree, within a
  // degree by direction (as listed in the options), then from the strongest
  // ridge to the weakest.
  std::vector<DistortionCandidate> candidates;
};

// Fits a BernsteinDistortion (on the bounding box of `measured`) to the pairs
// (measured[k], expected[k]) of every frame k, choosing degree and ridge by
// cross-validation over frames (one frame, or one fold of frames, held out
// at a time; see max_folds) with the one-standard-error rule, so
// that pure noise yields the identity. Throws InputError when the frames are
// too few, disagree in size, have fewer points than the lowest degree's
// coefficients, or span a flat box.
DistortionFit FitDistortion(const std::vector<PointCloud>& measured,
                            const std::vector<PointCloud>& expected,
                            const DistortionOptions& options = {});

// Two lines for people: the chosen model (or that none was chosen) and the
// uncorrected, fitted and cross-validated residuals.
std::string DescribeDistortionFit(const DistortionFit& fit);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_DISTORTION_FIT_H_
