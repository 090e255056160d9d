#include "ciscal/solvers/distortion/distortion_fit.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "ciscal/core/error.h"

namespace ciscal {
namespace {

double SquaredError(const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& b) {
  return (a - b).squaredNorm();
}

// Cross-validation statistics from the per-fold squared errors.
DistortionCandidate MakeCandidate(int degree, double ridge,
                                  const std::vector<double>& sum_squares,
                                  const std::vector<int>& counts) {
  const int k = static_cast<int>(sum_squares.size());
  double total = 0.0, mean_of_means = 0.0;
  int points = 0;
  for (int f = 0; f < k; ++f) {
    total += sum_squares[f];
    points += counts[f];
    mean_of_means += sum_squares[f] / counts[f] / k;
  }
  double variance = 0.0;
  for (int f = 0; f < k; ++f) {
    const double d = sum_squares[f] / counts[f] - mean_of_means;
    variance += d * d / (k - 1);
  }
  DistortionCandidate candidate;
  candidate.degree = degree;
  candidate.ridge = ridge;
  candidate.cv_rms_mm = std::sqrt(total / points);
  candidate.cv_standard_error_mm2 = std::sqrt(variance / k);
  return candidate;
}

void CheckInput(const std::vector<PointCloud>& measured,
                const std::vector<PointCloud>& expected,
                const DistortionOptions& options) {
  options.Validate();
  CHECK_EQ(measured.size(), expected.size());
  const int frames = static_cast<int>(measured.size());
  if (frames < options.min_frames) {
    throw InputError("distortion fit needs at least " +
                     std::to_string(options.min_frames) +
                     " calibration frames for leave-one-frame-out "
                     "cross-validation, got " +
                     std::to_string(frames));
  }
  int points = 0;
  for (int f = 0; f < frames; ++f) {
    if (measured[f].size() != expected[f].size() || measured[f].empty()) {
      throw InputError("distortion fit: frame " + std::to_string(f) + " has " +
                       std::to_string(measured[f].size()) + " measured and " +
                       std::to_string(expected[f].size()) +
                       " expected points; they must agree and not be empty");
    }
    points += measured[f].size();
  }
  const int m = options.min_degree + 1;
  if (points < m * m * m) {
    throw InputError("distortion fit of degree " +
                     std::to_string(options.min_degree) + " needs at least " +
                     std::to_string(m * m * m) + " point pairs, got " +
                     std::to_string(points));
  }
  const Box3 box = BoundingBox(measured);
  const Vec3 extent = box.max - box.min;
  if (extent.minCoeff() <= 0.0) {
    throw InputError(
        "distortion fit: the measured points span no volume (bounding box "
        "extent " +
        std::to_string(extent.x()) + " x " + std::to_string(extent.y()) +
        " x " + std::to_string(extent.z()) +
        " mm); the calibration object must be moved in all three directions");
  }
}

}  // namespace

void DistortionOptions::Validate() const {
  if (min_degree < 1 || max_degree < min_degree || max_degree > 8) {
    throw InputError(
        "distortion degrees must satisfy 1 <= min <= max <= 8, got " +
        std::to_string(min_degree) + ".." + std::to_string(max_degree));
  }
  if (ridges.empty() || directions.empty()) {
    throw InputError("distortion fit needs at least one ridge and direction");
  }
  for (double ridge : ridges) {
    if (!(ridge >= 0.0 && std::isfinite(ridge))) {
      throw InputError("distortion ridge weights must be finite and >= 0");
    }
  }
  if (!(standard_errors >= 0.0 && std::isfinite(standard_errors))) {
    throw InputError("distortion standard_errors must be finite and >= 0");
  }
  if (min_frames < 2 || max_folds < 2) {
    throw InputError(
        "distortion cross-validation needs min_frames >= 2 and "
        "max_folds >= 2, got " +
        std::to_string(min_frames) + " and " + std::to_string(max_folds));
  }
}

DistortionFit FitDistortion(const std::vector<PointCloud>& measured,
                            const std::vector<PointCloud>& expected,
                            const DistortionOptions& options) {
  CheckInput(measured, expected, options);
  const int frames = static_cast<int>(measured.size());
  const Box3 box = BoundingBox(measured);
  DistortionFit fit;
  fit.num_frames = frames;

  std::vector<double> identity_errors(frames);
  std::vector<int> counts(frames);
  for (int f = 0; f < frames; ++f) {
    identity_errors[f] =
        SquaredError(measured[f].points(), expected[f].points());
    counts[f] = measured[f].size();
    fit.num_points += counts[f];
  }
  // Strongest ridge first, so that candidates go from simple to flexible.
  std::vector<double> ridges = options.ridges;
  std::sort(ridges.begin(), ridges.end(), std::greater<double>());
  // Frames are dealt round-robin into at most `max_folds` folds (one frame
  // per fold when there are few, leave-one-frame-out). Per degree: each
  // fold's normal equations once; a fit without the fold is the total minus
  // it.
  const int folds = std::min(frames, options.max_folds);
  std::vector<double> fold_identity(folds, 0.0);
  std::vector<int> fold_counts(folds, 0);
  for (int f = 0; f < frames; ++f) {
    fold_identity[f % folds] += identity_errors[f];
    fold_counts[f % folds] += counts[f];
  }
  fit.candidates.push_back(MakeCandidate(0, 0.0, fold_identity, fold_counts));
  fit.uncorrected_rms_mm = fit.candidates[0].cv_rms_mm;
  // Candidates from simple to flexible: by degree, then direction, then
  // from the strongest ridge to the weakest.
  const Box3 expected_box = BoundingBox(expected);
  std::vector<DistortionNormalEquations> totals;  // one per candidate model
  std::vector<Box3> boxes;
  for (int degree = options.min_degree; degree <= options.max_degree;
       ++degree) {
    for (DistortionDirection direction : options.directions) {
      const bool field = direction == DistortionDirection::kField;
      // The field maps true onto measured points, the correction back.
      const std::vector<PointCloud>& from = field ? expected : measured;
      const std::vector<PointCloud>& to = field ? measured : expected;
      const Box3& model_box = field ? expected_box : box;
      std::vector<DistortionNormalEquations> per_fold(folds);
      DistortionNormalEquations total;
      for (int f = 0; f < frames; ++f) {
        const DistortionNormalEquations frame = BernsteinNormalEquations(
            model_box, degree, from[f].points(), to[f].points());
        per_fold[f % folds] += frame;
        total += frame;
      }
      // held_out[r][i]: squared error on fold i fitted without it, ridge r.
      std::vector<std::vector<double>> held_out(
          ridges.size(), std::vector<double>(folds, 0.0));
      DistortionNormalEquations fit_without;  // one buffer for every fold
      BernsteinDistortion model{model_box, degree, {}, direction};
      for (int i = 0; i < folds; ++i) {
        fit_without = total;
        fit_without -= per_fold[i];
        const std::vector<Eigen::MatrixX3d> solutions =
            SolveBernsteinDistortion(fit_without, ridges);
        for (size_t r = 0; r < ridges.size(); ++r) {
          model.coefficients = solutions[r];
          for (int f = i; f < frames; f += folds) {
            held_out[r][i] += SquaredError(model.Correct(measured[f].points()),
                                           expected[f].points());
          }
        }
      }
      for (size_t r = 0; r < ridges.size(); ++r) {
        fit.candidates.push_back(
            MakeCandidate(degree, ridges[r], held_out[r], fold_counts));
        fit.candidates.back().direction = direction;
        fit.candidates.back().model_index = static_cast<int>(totals.size());
      }
      totals.push_back(std::move(total));
      boxes.push_back(model_box);
    }
  }

  const DistortionCandidate* best = &fit.candidates[0];
  for (const DistortionCandidate& c : fit.candidates) {
    if (c.cv_rms_mm < best->cv_rms_mm) best = &c;
  }
  const double threshold =
      best->cv_rms_mm * best->cv_rms_mm +
      options.standard_errors * best->cv_standard_error_mm2;
  const DistortionCandidate* chosen = best;
  for (const DistortionCandidate& c : fit.candidates) {
    if (c.cv_rms_mm * c.cv_rms_mm <= threshold) {
      chosen = &c;
      break;
    }
  }

  fit.degree = chosen->degree;
  fit.ridge = chosen->ridge;
  fit.cv_rms_mm = chosen->cv_rms_mm;
  fit.model.box = box;
  fit.model.degree = chosen->degree;
  fit.model.direction = chosen->direction;
  if (chosen->degree > 0) {
    fit.model.box = boxes[chosen->model_index];
    fit.model.coefficients = SolveBernsteinDistortion(
        totals[chosen->model_index], {chosen->ridge})[0];
  }
  fit.num_coefficients = fit.model.NumCoefficients();
  double sum_squares = 0.0;
  for (int f = 0; f < frames; ++f) {
    sum_squares += SquaredError(fit.model.Correct(measured[f].points()),
                                expected[f].points());
  }
  fit.fit_rms_mm = std::sqrt(sum_squares / fit.num_points);
  return fit;
}

std::string DescribeDistortionFit(const DistortionFit& fit) {
  char buffer[512];
  const int n =
      std::snprintf(buffer, sizeof(buffer),
                    "Distortion fit on %d frames, %d points: ", fit.num_frames,
                    fit.num_points);
  std::string text(buffer, n);
  if (fit.degree == 0) {
    text +=
        "no correction (no candidate is better than the identity by more "
        "than the cross-validation's standard error)\n";
  } else {
    std::snprintf(buffer, sizeof(buffer),
                  "degree %d %s, ridge %.0e, %d coefficients\n", fit.degree,
                  DistortionDirectionName(fit.model.direction), fit.ridge,
                  fit.num_coefficients);
    text += buffer;
  }
  std::snprintf(buffer, sizeof(buffer),
                "  |C - C_expected| RMS %.4f mm uncorrected, %.4f mm fitted, "
                "%.4f mm cross-validated\n",
                fit.uncorrected_rms_mm, fit.fit_rms_mm, fit.cv_rms_mm);
  return text + buffer;
}

}  // namespace ciscal
