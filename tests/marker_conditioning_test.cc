#include "ciscal/solvers/pivot/marker_conditioning.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ciscal/core/error.h"
#include "ciscal/sim/synthetic.h"
#include "ciscal/solvers/methods/pivot_methods.h"

namespace ciscal {
namespace {

using testing::HasSubstr;

// A 3-marker probe on an 80 mm line with the middle marker
// `offset_mm` off it, pivoted as PivotScenario does (tip 150 mm below the
// markers, +-30 degrees), marker noise `sigma_mm`.
SyntheticPivot NearlyCollinear(double offset_mm, double sigma_mm, int frames,
                               uint64_t seed) {
  Rng rng(seed);
  PivotScenario scenario;
  scenario.num_markers = 3;
  scenario.num_frames = frames;
  SyntheticPivot rec = GeneratePivotRecording(scenario, &rng);
  Eigen::Matrix3Xd line(3, 3);
  line.col(0) = Vec3(-40, 0, 0);
  line.col(1) = Vec3(0, offset_mm, 0);
  line.col(2) = Vec3(40, 0, 0);
  rec.geometry = PointCloud(line);
  for (size_t k = 0; k < rec.frames.size(); ++k) {
    rec.frames[k] =
        AddNoise(rec.geometry.Transformed(rec.poses[k]), sigma_mm, &rng);
  }
  return rec;
}

MarkerConditioning Conditioning(const SyntheticPivot& rec) {
  return MeasureMarkerConditioning(
      rec.frames, EstimateProbePoses(rec.frames, RegistrationMethod::kHorn));
}

TEST(MarkerConditioning, MeasuresTheRotationUncertaintyAboutTheWeakestAxis) {
  // sqrt(l1 + l2) of (-40, 0, 0), (0, d, 0), (40, 0, 0) is d sqrt(2/3).
  const MarkerConditioning thin =
      Conditioning(NearlyCollinear(0.1, 0.1, 12, 1));
  EXPECT_NEAR(thin.weakest_spread_mm, 0.1 * std::sqrt(2.0 / 3.0), 0.02);
  EXPECT_GT(thin.rotation_sigma_deg, 20.0);
  const MarkerConditioning one_mm =
      Conditioning(NearlyCollinear(1.0, 0.1, 12, 1));
  EXPECT_GT(one_mm.rotation_sigma_deg, kMaxPoseRotationSigmaDeg);
  // The noise of the registrations' residuals: PA1's geometry is frame 1's
  // noisy markers, so a registration sees sqrt(2) sigma.
  Rng rng(2);
  PivotScenario usual;
  usual.noise_sigma_mm = 0.5;
  const SyntheticPivot rec = GeneratePivotRecording(usual, &rng);
  const MarkerConditioning good = Conditioning(rec);
  EXPECT_NEAR(good.noise_sigma_mm, 0.5 * std::sqrt(2.0), 0.1);
  EXPECT_LT(good.rotation_sigma_deg, 1.0);
  EXPECT_NO_THROW(CheckPoseMethodConditioning(good));
  EXPECT_THAT([&] { CheckPoseMethodConditioning(thin); },
              testing::ThrowsMessage<InputError>(
                  HasSubstr("nearly collinear for their noise")));
}

// The closed form and the pose model must refuse such a probe or report an
// uncertainty that holds the true post; the joint marker model must give a
// post inside its own 95% ellipsoid. Before the check, the closed form put
// the post tens of mm off, far outside its claimed ellipsoid, and exited 0.
TEST(MarkerConditioning, NearlyCollinearProbeIsRefusedOrCovered) {
  for (const double offset : {0.1, 1.0}) {
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      const SyntheticPivot rec = NearlyCollinear(offset, 0.1, 30, seed);
      const std::string what = "offset " + std::to_string(offset) +
                               " mm, seed " + std::to_string(seed);
      for (const char* id : {"algebraic", "pose"}) {
        try {
          const PivotEstimate estimate =
              EstimatePivot(FindPivotMethod(id), rec.frames, {});
          EXPECT_LE(
              MahalanobisSquared(estimate.post, estimate.pivot.post - rec.post),
              kChiSquare3Dof95)
              << id << ", " << what << ": post "
              << (estimate.pivot.post - rec.post).norm()
              << " mm off, claimed 95% radius "
              << estimate.post.semi_axes_95_mm.maxCoeff();
        } catch (const InputError& error) {
          EXPECT_THAT(error.what(), HasSubstr("--model=markers")) << what;
        }
      }
      const PivotEstimate joint =
          EstimatePivot(FindPivotMethod("markers"), rec.frames, {});
      const double error = (joint.pivot.post - rec.post).norm();
      EXPECT_LT(error, 1.0) << what;
      // Coverage at the 99.9% level (chi-square 3 dof: 16.27), so that the
      // fixed seeds test calibration, not luck.
      EXPECT_LE(MahalanobisSquared(joint.post, joint.pivot.post - rec.post),
                16.27)
          << what << ": joint post " << error << " mm off, 95% radius "
          << joint.post.semi_axes_95_mm.maxCoeff();
    }
  }
}

}  // namespace
}  // namespace ciscal
