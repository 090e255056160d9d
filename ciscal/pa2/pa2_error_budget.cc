#include "ciscal/pa2/pa2_error_budget.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <random>

#include "ciscal/core/error.h"
#include "ciscal/sim/random.h"
#include "ciscal/sim/synthetic.h"
#include "ciscal/solvers/registration/point_uncertainty.h"
#include "ciscal/solvers/registration/registration_error_theory.h"

namespace ciscal {
namespace {

std::vector<PointCloud> Noisy(const std::vector<PointCloud>& frames,
                              double sigma_mm, Rng* rng) {
  std::vector<PointCloud> noisy;
  noisy.reserve(frames.size());
  for (const PointCloud& frame : frames) {
    noisy.push_back(AddNoise(frame, sigma_mm, rng));
  }
  return noisy;
}

NoiseEstimate MakeNoiseEstimate(double sum_squares, double dof) {
  NoiseEstimate estimate;
  estimate.dof = std::max(dof, 1.0);
  estimate.sigma_mm = std::sqrt(sum_squares / estimate.dof);
  return estimate;
}

// The one-sided upper confidence bound of sigma at `confidence`:
// sigma sqrt(dof / chi2_{1-confidence}(dof)), the chi-square quantile by the
// Wilson-Hilferty approximation (within 1% from 10 degrees of freedom).
double UpperBound(const NoiseEstimate& estimate, double confidence) {
  if (confidence <= 0.0) return estimate.sigma_mm;
  // The standard normal quantile of 1 - confidence, by bisection on erfc.
  double lo = -10.0, hi = 0.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(-mid / std::sqrt(2.0)) < 1.0 - confidence ? lo : hi) = mid;
  }
  const double k = estimate.dof, z = 0.5 * (lo + hi);
  const double chi2 =
      k * std::pow(1.0 - 2.0 / (9.0 * k) + z * std::sqrt(2.0 / (9.0 * k)), 3);
  return estimate.sigma_mm * std::sqrt(k / std::max(chi2, 1e-12));
}

// Sum of squared residuals of the registration of `from` onto `to`, and its
// degrees of freedom (3 per point less the transform's 6).
void AddRegistrationResiduals(const PointCloud& from, const PointCloud& to,
                              RegistrationMethod method, double* sum_squares,
                              double* dof) {
  const Rigid3 transform = Register(method, from, to);
  *sum_squares +=
      (from.Transformed(transform).points() - to.points()).squaredNorm();
  *dof += 3.0 * from.size() - 6.0;
}

std::vector<PointCloud> PivotFramesUsed(const Pa2Input& input,
                                        const Pa2Result& nominal) {
  std::vector<PointCloud> frames;
  for (int k : nominal.pivot_frames) {
    frames.push_back(input.pa1.empivot.frames[k]);
  }
  return frames;
}

// Per coordinate, from the residuals of the probe geometry registered onto
// each corrected frame; `fitted_geometry`: the geometry was fitted to these
// frames, which takes its degrees of freedom.
NoiseEstimate EstimateProbeSigma(const Pa2Result& nominal,
                                 const std::vector<PointCloud>& frames,
                                 RegistrationMethod method,
                                 bool fitted_geometry) {
  const PointCloud& geometry = nominal.navigation.em_pivot.geometry;
  double sum_squares = 0.0, dof = 0.0;
  for (const PointCloud& frame :
       CorrectFrames(nominal.distortion.model, frames)) {
    AddRegistrationResiduals(geometry, frame, method, &sum_squares, &dof);
  }
  if (fitted_geometry) dof -= 3.0 * geometry.size() - 6.0;
  return MakeNoiseEstimate(sum_squares, dof);
}

// Per coordinate, from the distortion fit's residuals (the correction's
// coefficients take their degrees of freedom).
NoiseEstimate EstimateCalibrationSigma(const DistortionFit& fit) {
  return MakeNoiseEstimate(fit.fit_rms_mm * fit.fit_rms_mm * fit.num_points,
                           3.0 * fit.num_points - fit.num_coefficients);
}

NoiseEstimate EstimateOpticalSigma(const Pa2Input& input,
                                   const Pa2Options& options) {
  const CalBody& body = input.pa1.calbody;
  double sum_squares = 0.0, dof = 0.0;
  for (const CalFrame& frame : input.pa1.calreadings) {
    AddRegistrationResiduals(body.em_base_optical, frame.em_base_optical,
                             options.calibration.registration, &sum_squares,
                             &dof);
    AddRegistrationResiduals(body.object_optical, frame.object_optical,
                             options.calibration.registration, &sum_squares,
                             &dof);
  }
  return MakeNoiseEstimate(sum_squares, dof);
}

// The change of the fitted coefficients when the displacements the fit saw
// change by `delta` (3 x N, all frames' points in order): the fit is linear
// in them, min (1/N) |A c - y|^2 + ridge |c|^2, with A held at the nominal
// measured points (first order).
class DistortionPerturbation {
 public:
  // `from`: the points the model is evaluated at (measured for the
  // correction, true for the field).
  DistortionPerturbation(const DistortionFit& fit, const Eigen::Matrix3Xd& from)
      : design_(BernsteinDesignMatrix(fit.model.box, fit.degree, from)) {
    Eigen::MatrixXd system = design_.transpose() * design_;
    system.diagonal().array() += fit.ridge * from.cols();
    llt_.compute(system);
  }

  Eigen::MatrixX3d CoefficientChange(const Eigen::Matrix3Xd& delta) const {
    return llt_.solve(design_.transpose() * delta.transpose());
  }

 private:
  Eigen::MatrixXd design_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

Eigen::Matrix3Xd Stack(const std::vector<PointCloud>& frames) {
  int total = 0;
  for (const PointCloud& frame : frames) total += frame.size();
  Eigen::Matrix3Xd stacked(3, total);
  int at = 0;
  for (const PointCloud& frame : frames) {
    stacked.middleCols(at, frame.size()) = frame.points();
    at += frame.size();
  }
  return stacked;
}

}  // namespace

const char* ErrorSourceName(ErrorSource source) {
  switch (source) {
    case ErrorSource::kDistortionFit:
      return "distortion_fit";
    case ErrorSource::kPivot:
      return "pivot";
    case ErrorSource::kFiducials:
      return "fiducials";
    case ErrorSource::kNavigation:
      return "navigation";
    case ErrorSource::kAll:
      return "all";
  }
  return "unknown";
}

void ErrorBudgetOptions::Validate() const {
  if (!(sigma_confidence >= 0.0 && sigma_confidence < 1.0)) {
    throw InputError("sigma_confidence must be in [0, 1), got " +
                     std::to_string(sigma_confidence));
  }
  if (trials < 20 || trials > 100000) {
    throw InputError("error budget trials must be between 20 and 100000, got " +
                     std::to_string(trials));
  }
  for (double sigma : {em_sigma_mm, optical_sigma_mm, ct_sigma_mm}) {
    if (!(sigma >= 0.0 && sigma < 1e3)) {
      throw InputError(
          "error budget noise levels must be between 0 and 1000 "
          "mm, got " +
          std::to_string(sigma));
    }
  }
}

ErrorBudget PredictNavigationError(const Pa2Input& input,
                                   const Pa2Options& options,
                                   const Pa2Result& nominal,
                                   const ErrorBudgetOptions& budget_options) {
  budget_options.Validate();
  ErrorBudget budget;
  budget.trials = budget_options.trials;
  budget.seed = budget_options.seed;
  const double given = budget_options.em_sigma_mm;
  const std::vector<PointCloud> pivot_frames = PivotFramesUsed(input, nominal);
  std::vector<PointCloud> probe_frames = input.em_fiducials;
  probe_frames.insert(probe_frames.end(), input.em_nav.begin(),
                      input.em_nav.end());
  budget.confidence = budget_options.sigma_confidence;
  const auto level = [&](double given_sigma, const NoiseEstimate& estimate,
                         NoiseLevel* out) {
    out->estimate = estimate;
    out->given = given_sigma > 0.0;
    out->used_mm =
        out->given ? given_sigma : UpperBound(estimate, budget.confidence);
  };
  level(given,
        EstimateProbeSigma(nominal, pivot_frames,
                           options.calibration.registration, true),
        &budget.em_pivot);
  level(given,
        EstimateProbeSigma(nominal, probe_frames,
                           options.calibration.registration, false),
        &budget.em_probe);
  level(given, EstimateCalibrationSigma(nominal.distortion),
        &budget.em_calibration);
  level(budget_options.optical_sigma_mm, EstimateOpticalSigma(input, options),
        &budget.optical);
  budget.ct_sigma_mm = budget_options.ct_sigma_mm;

  const Pa1Input& pa1 = input.pa1;
  const DistortionFit& fit = nominal.distortion;
  const Pa2Navigation& nav = nominal.navigation;
  const int num_points = nav.tips_in_ct.size();
  budget.points.resize(num_points);

  // Fitzpatrick's prediction from the registration's own FRE.
  const int n_fiducials = nav.fiducials_in_em.size();
  const double fle_rms =
      n_fiducials > 2 ? nav.fre_rms_mm / std::sqrt(1.0 - 2.0 / n_fiducials)
                      : 0.0;
  for (int k = 0; k < num_points; ++k) {
    budget.points[k].fitzpatrick_tre_rms_mm =
        PredictedTreRms(nav.fiducials_in_em, nav.tips_in_em.point(k), fle_rms);
  }

  // The displacements the fit saw: true - measured for the correction,
  // measured - true for the field.
  const bool field = fit.model.direction == DistortionDirection::kField;
  const auto displacement = [&](const std::vector<CalFrame>& frames) {
    std::vector<PointCloud> measured;
    for (const CalFrame& frame : frames) measured.push_back(frame.object_em);
    const Eigen::Matrix3Xd d =
        Stack(ComputeCExpected(pa1.calbody, frames,
                               options.calibration.registration)) -
        Stack(measured);
    return field ? Eigen::Matrix3Xd(-d) : d;
  };
  const Eigen::Matrix3Xd nominal_displacement = displacement(pa1.calreadings);
  std::optional<DistortionPerturbation> perturbation;
  if (fit.degree > 0) {
    std::vector<PointCloud> from;
    for (const CalFrame& frame : pa1.calreadings) {
      from.push_back(frame.object_em);
    }
    perturbation.emplace(
        fit, field ? Stack(ComputeCExpected(pa1.calbody, pa1.calreadings,
                                            options.calibration.registration))
                   : Stack(from));
  }
  Pa2Options trial_options = options;
  trial_options.calibration.refine.compute_covariance = false;
  const double em = budget.em_probe.used_mm;
  for (int s = 0; s < kNumErrorSources; ++s) {
    const ErrorSource source = static_cast<ErrorSource>(s);
    const bool all = source == ErrorSource::kAll;
    const auto on = [&](ErrorSource which) { return all || source == which; };
    std::vector<Eigen::Matrix3d> second_moment(num_points,
                                               Eigen::Matrix3d::Zero());
    for (int t = 0; t < budget.trials; ++t) {
      // Trial t of source s draws from its own stream (the one seeding
      // scheme, all 64 bits of the seed): the figures do not depend on which
      // sources ran before.
      Rng rng = TrialRng(budget.seed, s * budget.trials + t);
      BernsteinDistortion model = fit.model;
      if (on(ErrorSource::kDistortionFit) && perturbation) {
        std::vector<CalFrame> frames = pa1.calreadings;
        for (CalFrame& frame : frames) {
          frame.em_base_optical =
              AddNoise(frame.em_base_optical, budget.optical.used_mm, &rng);
          frame.object_optical =
              AddNoise(frame.object_optical, budget.optical.used_mm, &rng);
          frame.object_em =
              AddNoise(frame.object_em, budget.em_calibration.used_mm, &rng);
        }
        model.coefficients += perturbation->CoefficientChange(
            displacement(frames) - nominal_displacement);
      }
      const PointCloud ct =
          on(ErrorSource::kFiducials)
              ? AddNoise(input.ct_fiducials, budget.ct_sigma_mm, &rng)
              : input.ct_fiducials;
      const std::vector<PointCloud> fiducials =
          on(ErrorSource::kFiducials) ? Noisy(input.em_fiducials, em, &rng)
                                      : input.em_fiducials;
      const std::vector<PointCloud> nav_frames =
          on(ErrorSource::kNavigation) ? Noisy(input.em_nav, em, &rng)
                                       : input.em_nav;
      const bool new_pivot =
          on(ErrorSource::kPivot) || on(ErrorSource::kDistortionFit);
      const Pa2Navigation trial =
          new_pivot
              ? NavigateInCt(
                    model,
                    on(ErrorSource::kPivot)
                        ? Noisy(pivot_frames, budget.em_pivot.used_mm, &rng)
                        : pivot_frames,
                    fiducials, ct, nav_frames, trial_options)
              : NavigateWithProbe(model, nav.em_pivot, fiducials, ct,
                                  nav_frames, options.calibration.registration);
      for (int k = 0; k < num_points; ++k) {
        const Vec3 move = trial.tips_in_ct.point(k) - nav.tips_in_ct.point(k);
        second_moment[k] += move * move.transpose() / budget.trials;
      }
    }
    for (int k = 0; k < num_points; ++k) {
      budget.points[k].radius_95_mm[s] =
          MakePointUncertainty(second_moment[k]).semi_axes_95_mm.maxCoeff();
    }
  }
  return budget;
}

}  // namespace ciscal
