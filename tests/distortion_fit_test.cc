// Fitting and selecting the EM distortion correction on seeded synthetic PA1
// data sets with a known polynomial distortion, and on undistorted ones.

#include "ciscal/solvers/distortion/distortion_fit.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "ciscal/core/error.h"
#include "ciscal/pa1/pa1_pipeline.h"
#include "ciscal/sim/synthetic.h"
#include "ciscal/solvers/distortion/distortion_correction.h"

namespace ciscal {
namespace {

using testing::AllOf;
using testing::HasSubstr;

constexpr RegistrationMethod kHorn = RegistrationMethod::kHorn;

// The centre and half-size of the box around the true calibration points.
PolynomialDistortion DistortionOver(const std::vector<PointCloud>& points,
                                    int degree, double strength_mm, Rng* rng) {
  const Box3 box = BoundingBox(points);
  return RandomPolynomialDistortion((box.min + box.max) / 2.0,
                                    (box.max - box.min).maxCoeff() / 2.0,
                                    degree, strength_mm, rng);
}

double CorrectedPostError(const Pa1Dataset& data, const DistortionFit& fit) {
  const CorrectedFrames corrected =
      CorrectDistortion(fit.model, data.empivot.frames);
  return (CalibrateMarkerPivot(corrected.frames, kHorn).post -
          data.truth.em_post)
      .norm();
}

double UncorrectedPostError(const Pa1Dataset& data) {
  return (CalibrateMarkerPivot(data.empivot.frames, kHorn).post -
          data.truth.em_post)
      .norm();
}

TEST(DistortionFitTest, UndoesAKnownPolynomialDistortionToWithinTheNoise) {
  constexpr double kNoise = 0.1;  // mm per coordinate
  for (uint64_t seed : {1, 2, 3}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Rng rng(seed);
    Pa1Dataset data = GeneratePa1Dataset({}, &rng);
    const Pa1Dataset truth = data;
    const PolynomialDistortion distortion =
        DistortionOver(data.truth.c_expected, 3, 3.0, &rng);
    DistortEmMeasurements(distortion, kNoise, &rng, &data);

    const DistortionFit fit =
        FitDistortionFromCalibration(data.calbody, data.calreadings, kHorn);
    EXPECT_GE(fit.degree, 2);
    EXPECT_GT(fit.uncorrected_rms_mm, 1.0);
    // The noise's 3D RMS; the fit and the held-out frames come close to it.
    const double noise_rms = std::sqrt(3.0) * kNoise;
    EXPECT_LT(fit.fit_rms_mm, noise_rms);
    EXPECT_LT(fit.cv_rms_mm, 1.5 * noise_rms);

    // Fresh points inside the calibration volume, distorted then corrected.
    const Box3 box = fit.model.box;
    const Eigen::Matrix3Xd unit =
        (RandomPoints(500, 1.0, &rng).points().array() + 1.0) / 2.0;
    const PointCloud inside(box.min.replicate(1, 500) +
                            (box.max - box.min).asDiagonal() * unit);
    const PointCloud corrected(
        fit.model.Correct(distortion.Apply(inside).points()));
    // What remains of the distortion is below the measurement noise.
    EXPECT_LT(ComparePoints(corrected.points(), inside.points()).rms,
              noise_rms);

    const double before = UncorrectedPostError(data);
    const double after = CorrectedPostError(data, fit);
    std::printf(
        "seed %d: degree %d ridge %.0e, C RMS %.3f -> fit %.3f, cv "
        "%.3f mm; EM post error %.3f -> %.3f mm\n",
        static_cast<int>(seed), fit.degree, fit.ridge, fit.uncorrected_rms_mm,
        fit.fit_rms_mm, fit.cv_rms_mm, before, after);
    EXPECT_LT(after, 0.5 * before);
    EXPECT_LT(after, 0.5);
  }
}

TEST(DistortionFitTest, LeavesAnUndistortedNoisySetAlone) {
  constexpr double kNoise = 0.5;  // like course set b
  int identity = 0;
  for (uint64_t seed : {21, 22, 23, 24, 25}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Rng rng(seed);
    Pa1Scenario scenario;
    scenario.em_noise_mm = kNoise;
    const Pa1Dataset data = GeneratePa1Dataset(scenario, &rng);
    const DistortionFit fit =
        FitDistortionFromCalibration(data.calbody, data.calreadings, kHorn);
    if (fit.degree == 0) ++identity;
    // Whatever was chosen moves the pivot markers by far less than the noise.
    const CorrectedFrames corrected =
        CorrectDistortion(fit.model, data.empivot.frames);
    for (size_t k = 0; k < corrected.frames.size(); ++k) {
      EXPECT_LT(ComparePoints(corrected.frames[k].points(),
                              data.empivot.frames[k].points())
                    .max,
                0.2 * kNoise);
    }
    EXPECT_LT(CorrectedPostError(data, fit), UncorrectedPostError(data) + 0.05);
  }
  EXPECT_GE(identity, 4) << "pure noise should mostly give no correction";
}

TEST(DistortionFitTest, ReportsTheCandidatesSimplestFirst) {
  Rng rng(31);
  const Pa1Dataset data = GeneratePa1Dataset({}, &rng);
  DistortionOptions options;
  options.max_degree = 3;
  options.ridges = {1e-6, 1e-3, 1e-4};  // in any order
  const DistortionFit fit = FitDistortionFromCalibration(
      data.calbody, data.calreadings, kHorn, options);
  ASSERT_EQ(fit.candidates.size(), 1u + 3 * 3);
  EXPECT_EQ(fit.candidates[0].degree, 0);
  EXPECT_EQ(fit.candidates[1].degree, 1);
  EXPECT_EQ(fit.candidates[1].ridge, 1e-3);
  EXPECT_EQ(fit.candidates[2].ridge, 1e-4);
  EXPECT_EQ(fit.candidates[3].ridge, 1e-6);
  EXPECT_EQ(fit.candidates[4].degree, 2);
  EXPECT_EQ(fit.candidates.back().degree, 3);
  // Noise-free and undistorted: C equals C_expected, nothing to correct.
  EXPECT_EQ(fit.degree, 0);
  EXPECT_EQ(fit.num_coefficients, 0);
  EXPECT_LT(fit.uncorrected_rms_mm, 1e-9);
  EXPECT_EQ(fit.num_frames, 8);
  EXPECT_EQ(fit.num_points, 8 * 27);
}

TEST(DistortionFitTest, ChoosesTheSimplestCandidateWithinOneStandardError) {
  constexpr int kSeed = 32;
  Rng rng(kSeed);
  Pa1Dataset data = GeneratePa1Dataset({}, &rng);
  DistortEmMeasurements(DistortionOver(data.truth.c_expected, 2, 0.3, &rng),
                        0.2, &rng, &data);
  // A weak distortion against the noise, so the three rules differ.
  size_t previous = std::numeric_limits<size_t>::max();
  for (double standard_errors : {0.0, 1.0, 3.0}) {
    SCOPED_TRACE(standard_errors);
    DistortionOptions options;
    options.max_degree = 3;
    options.standard_errors = standard_errors;
    const DistortionFit fit = FitDistortionFromCalibration(
        data.calbody, data.calreadings, kHorn, options);
    const DistortionCandidate* best = &fit.candidates[0];
    for (const DistortionCandidate& c : fit.candidates) {
      if (c.cv_rms_mm < best->cv_rms_mm) best = &c;
    }
    const double threshold = std::pow(best->cv_rms_mm, 2) +
                             standard_errors * best->cv_standard_error_mm2;
    size_t chosen = 0;
    while (std::pow(fit.candidates[chosen].cv_rms_mm, 2) > threshold) {
      ++chosen;
    }
    EXPECT_EQ(fit.degree, fit.candidates[chosen].degree);
    EXPECT_EQ(fit.ridge, fit.candidates[chosen].ridge);
    EXPECT_EQ(fit.cv_rms_mm, fit.candidates[chosen].cv_rms_mm);
    if (standard_errors == 0.0) {
      EXPECT_EQ(fit.cv_rms_mm, best->cv_rms_mm);
    }
    std::printf(
        "seed %d, %.0f standard errors: degree %d ridge %.0e cv %.4f mm\n",
        kSeed, standard_errors, fit.degree, fit.ridge, fit.cv_rms_mm);
    EXPECT_GE(fit.degree, 1);
    // More standard errors of tolerance: a simpler (earlier) candidate.
    EXPECT_LE(chosen, previous);
    previous = chosen;
  }
}

std::vector<PointCloud> RandomFrames(int frames, int points, Rng* rng) {
  std::vector<PointCloud> result;
  for (int k = 0; k < frames; ++k)
    result.push_back(RandomPoints(points, 50.0, rng));
  return result;
}

TEST(DistortionFitTest, RefusesTooLittleData) {
  Rng rng(41);
  const auto refused = [](const std::vector<PointCloud>& frames,
                          const std::vector<PointCloud>& expected) {
    try {
      FitDistortion(frames, expected);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::vector<PointCloud> two = RandomFrames(2, 27, &rng);
  EXPECT_THAT(
      refused(two, two),
      AllOf(HasSubstr("at least 3 calibration frames"), HasSubstr("got 2")));
  const std::vector<PointCloud> few = RandomFrames(3, 2, &rng);
  EXPECT_THAT(refused(few, few),
              AllOf(HasSubstr("degree 1 needs at least 8 point pairs"),
                    HasSubstr("got 6")));
  std::vector<PointCloud> flat = RandomFrames(3, 27, &rng);
  for (PointCloud& frame : flat) {
    Eigen::Matrix3Xd points = frame.points();
    points.row(2).setConstant(7.0);
    frame = PointCloud(points);
  }
  EXPECT_THAT(refused(flat, flat), HasSubstr("span no volume"));
  std::vector<PointCloud> short_frame = RandomFrames(3, 27, &rng);
  std::vector<PointCloud> expected = short_frame;
  expected[1] = RandomPoints(26, 50.0, &rng);
  EXPECT_THAT(refused(short_frame, expected),
              HasSubstr("frame 1 has 27 measured and 26 expected points"));
}

}  // namespace
}  // namespace ciscal
