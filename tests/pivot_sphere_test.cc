#include "ciscal/solvers/pivot/pivot_sphere.h"

#include <gtest/gtest.h>

#include "ciscal/core/error.h"
#include "ciscal/sim/synthetic.h"
#include "ciscal/solvers/pivot/probe_geometry_average.h"
#include "ciscal/solvers/pivot/probe_poses.h"
#include "ciscal/solvers/registration/horn_registration.h"

namespace ciscal {
namespace {

SyntheticPivot Recording(uint64_t seed, double sigma) {
  Rng rng(seed);
  PivotScenario scenario;
  scenario.noise_sigma_mm = sigma;
  return GeneratePivotRecording(scenario, &rng);
}

TEST(PivotSphere, ExactWithoutNoise) {
  const SyntheticPivot rec = Recording(21, 0.0);
  const ProbePoses probe =
      EstimateProbePoses(rec.frames, RegistrationMethod::kHorn);
  const PivotResult result = SolvePivotSphere(rec.frames, probe.poses);
  EXPECT_LT((result.post - rec.post).norm(), 1e-8);
  for (size_t k = 0; k < rec.poses.size(); ++k) {
    EXPECT_LT((probe.poses[k] * result.tip - rec.post).norm(), 1e-8);
  }
  EXPECT_LT(result.rms_mm, 1e-8);
}

TEST(PivotSphere, NoisyPostIsNearTheTruth) {
  const SyntheticPivot rec = Recording(22, 0.2);
  const ProbePoses probe =
      EstimateProbePoses(rec.frames, RegistrationMethod::kHorn);
  EXPECT_LT((SolvePivotSphere(rec.frames, probe.poses).post - rec.post).norm(),
            3.0);
}

TEST(PivotSphere, RefusesTooLittleRotation) {
  PivotScenario scenario;
  scenario.pivot_angle_deg = 2.0;
  Rng rng(23);
  const SyntheticPivot rec = GeneratePivotRecording(scenario, &rng);
  EXPECT_THROW(SolvePivotSphere(rec.frames, rec.poses), InputError);
}

TEST(ProbeGeometryAverage, ExactWithoutNoise) {
  const SyntheticPivot rec = Recording(24, 0.0);
  const AveragedProbePoses averaged =
      EstimateProbePosesAveraged(rec.frames, RegistrationMethod::kHorn);
  EXPECT_LE(averaged.iterations, 2);
  for (size_t k = 0; k < rec.frames.size(); ++k) {
    EXPECT_LT(ComparePoints(
                  averaged.probe.geometry.Transformed(averaged.probe.poses[k])
                      .points(),
                  rec.frames[k].points())
                  .max,
              1e-9);
  }
}

double FitResidual(const ProbePoses& probe,
                   const std::vector<PointCloud>& frames) {
  double sum = 0.0;
  for (size_t k = 0; k < frames.size(); ++k) {
    sum += (probe.geometry.Transformed(probe.poses[k]).points() -
            frames[k].points())
               .squaredNorm();
  }
  return sum;
}

TEST(ProbeGeometryAverage, ConvergesAndFitsBetterThanTheFirstFrame) {
  const SyntheticPivot rec = Recording(25, 0.5);
  const ProbePoses first =
      EstimateProbePoses(rec.frames, RegistrationMethod::kHorn);
  const AveragedProbePoses averaged =
      EstimateProbePosesAveraged(rec.frames, RegistrationMethod::kSvd);
  EXPECT_LE(averaged.last_change_mm, 1e-10);
  EXPECT_LT(averaged.iterations, 20);
  EXPECT_LT(FitResidual(averaged.probe, rec.frames),
            FitResidual(first, rec.frames));
  // Centred, as the probe frame is defined.
  EXPECT_LT(averaged.probe.geometry.Centroid().norm(), 1e-9);
  // Closer to the true shape (compared after registration).
  const auto shape_error = [&](const PointCloud& geometry) {
    const Rigid3 fit = RegisterHorn(geometry, rec.geometry);
    return ComparePoints(geometry.Transformed(fit).points(),
                         rec.geometry.points())
        .rms;
  };
  EXPECT_LT(shape_error(averaged.probe.geometry), shape_error(first.geometry));
}

}  // namespace
}  // namespace ciscal
