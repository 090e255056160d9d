// The PA2 pipeline on the course's debug sets (shared/data/pa2): output2
// against the expected one and against the generator's true CT positions,
// the error budget's coverage, and the distortion model chosen. Each test
// skips without the data.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "ciscal/core/pa2_io.h"
#include "ciscal/pa2/pa2_error_budget.h"
#include "ciscal/pa2/pa2_pipeline.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

class Pa2CourseTest : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = Pa2DataDir();
    if (dir_.empty())
      GTEST_SKIP() << "PA2 data not found (CISCAL_PA2_DATA_DIR)";
  }
  std::string Root(const std::string& set) const {
    return dir_ + "/pa2-debug-" + set;
  }
  std::string dir_;
};

std::vector<double> Distances(const PointCloud& a, const PointCloud& b) {
  std::vector<double> d;
  for (int k = 0; k < a.size(); ++k)
    d.push_back((a.point(k) - b.point(k)).norm());
  return d;
}

PointCloud TrueTips(const Auxiliary2& aux) {
  Eigen::Matrix3Xd points(3, aux.nav.size());
  for (size_t k = 0; k < aux.nav.size(); ++k) {
    points.col(k) = aux.nav[k].tip_in_ct;
  }
  return PointCloud(points);
}

double Max(const std::vector<double>& v) {
  return *std::max_element(v.begin(), v.end());
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Sets a and d have no EM noise or distortion: output2 prints two decimals,
// and a correct pipeline agrees with it to rounding; output1 as in PA1.
TEST_F(Pa2CourseTest, CleanSetsMatchTheExpectedOutputs) {
  for (const std::string set : {"a", "d"}) {
    const Pa2Result result = RunPa2(ReadPa2Input(Root(set)));
    const PointCloud expected = ReadOutput2(Root(set) + "-output2.txt");
    EXPECT_LT(Max(Distances(result.navigation.tips_in_ct, expected)), 0.015)
        << set;
    const Output1 output1 = ReadOutput1(Root(set) + "-output1.txt");
    EXPECT_LT((result.output1.em_post - output1.em_post).norm(), 0.015) << set;
    EXPECT_LT((result.output1.opt_post - output1.opt_post).norm(), 0.015)
        << set;
    ASSERT_EQ(result.output1.c_expected.size(), 125u);
    double worst = 0.0;
    for (size_t k = 0; k < 125; ++k) {
      worst = std::max(worst, (result.output1.c_expected[k].points() -
                               output1.c_expected[k].points())
                                  .cwiseAbs()
                                  .maxCoeff());
    }
    // As in PA1 (pa1_course_data_test.cc): the inputs' rounding to two
    // decimals moves C_expected by up to about 0.02 mm per frame on the
    // jiggled set d; over its 125 frames the largest coordinate difference
    // is 0.032 mm (RMS 0.012 mm over the 3375 points).
    EXPECT_LT(worst, set == "a" ? 0.015 : 0.035) << set;
  }
}

// Done-when: on the sets with EM noise (b) or distortion (c) the worst
// point's error against the truth is on average at least 20% smaller than
// that of the course's own output2, and nowhere more than 1.25x it.
TEST_F(Pa2CourseTest, WorstPointBeatsTheCourseOnNoisyAndDistortedSets) {
  double sum_ratio = 0.0;
  for (const std::string set : {"b", "c"}) {
    const Pa2Result result = RunPa2(ReadPa2Input(Root(set)));
    const PointCloud truth =
        TrueTips(ReadAuxiliary2(Root(set) + "-auxilliary2.txt"));
    const double ours = Max(Distances(result.navigation.tips_in_ct, truth));
    const double course =
        Max(Distances(ReadOutput2(Root(set) + "-output2.txt"), truth));
    const double ratio = ours / course;
    EXPECT_LE(ratio, 1.25) << set << ": ours " << ours << " course " << course;
    sum_ratio += ratio;
  }
  EXPECT_LE(sum_ratio / 2.0, 0.8);
}

// Done-when: the predicted 95% radii hold the true positions for at least
// 90% of the navigation points of the noisy and distorted sets, and are not
// inflated: median radius <= 3x the median error.
TEST_F(Pa2CourseTest, PredictedRadiiCoverTheTruthWithoutInflation) {
  std::vector<double> radii, errors;
  int covered = 0;
  for (const std::string set : {"b", "c"}) {
    const Pa2Input input = ReadPa2Input(Root(set));
    const Pa2Options options;
    const Pa2Result result = RunPa2(input, options);
    const ErrorBudget budget = PredictNavigationError(input, options, result);
    const std::vector<double> error =
        Distances(result.navigation.tips_in_ct,
                  TrueTips(ReadAuxiliary2(Root(set) + "-auxilliary2.txt")));
    for (size_t k = 0; k < error.size(); ++k) {
      const double radius =
          budget.points[k].radius_95_mm[static_cast<int>(ErrorSource::kAll)];
      covered += error[k] <= radius;
      radii.push_back(radius);
      errors.push_back(error[k]);
    }
  }
  EXPECT_GE(covered, std::ceil(0.9 * errors.size()));
  EXPECT_LE(Median(radii), 3.0 * Median(errors));
}

// The distortion model: none on the undistorted sets; on the distorted one
// the field model (measured = true + d(true), inverted), whose
// cross-validated residual is at the files' rounding, where the best
// correction model (the course's direction, any degree up to 6) stays
// several times above it: the inverse of a polynomial field is no
// polynomial.
TEST_F(Pa2CourseTest, DistortionModelChoice) {
  for (const std::string set : {"a", "b", "d"}) {
    const Pa2Input input = ReadPa2Input(Root(set));
    const DistortionFit fit = FitDistortionFromCalibration(
        input.pa1.calbody, input.pa1.calreadings, RegistrationMethod::kHorn,
        DefaultPa2Distortion());
    EXPECT_EQ(fit.degree, 0) << set;
  }
  const Pa2Input input = ReadPa2Input(Root("c"));
  const DistortionFit fit = FitDistortionFromCalibration(
      input.pa1.calbody, input.pa1.calreadings, RegistrationMethod::kHorn,
      DefaultPa2Distortion());
  EXPECT_EQ(fit.model.direction, DistortionDirection::kField);
  EXPECT_EQ(fit.degree, 5);
  EXPECT_LT(fit.cv_rms_mm, 0.01);
  double best_correction = 1e9;
  for (const DistortionCandidate& c : fit.candidates) {
    if (c.degree > 0 && c.direction == DistortionDirection::kCorrection) {
      best_correction = std::min(best_correction, c.cv_rms_mm);
    }
  }
  EXPECT_GT(best_correction, 5.0 * fit.cv_rms_mm);
}

}  // namespace
}  // namespace ciscal
