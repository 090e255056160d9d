#include "ciscal/pa1/pa1_pipeline.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ciscal/core/error.h"
#include "ciscal/sim/synthetic.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

Pa1Input InputOf(const Pa1Dataset& data) {
  return Pa1Input{data.calbody, data.calreadings, data.empivot, data.optpivot};
}

TEST(Pa1Pipeline, NoiseFreeDataGivesTheTruth) {
  Rng rng(42);
  const Pa1Dataset data = GeneratePa1Dataset(Pa1Scenario{}, &rng);
  for (RegistrationMethod method :
       {RegistrationMethod::kHorn, RegistrationMethod::kSvd}) {
    const Pa1Result result = RunPa1(InputOf(data), Pa1Options{method, {}, {}});
    EXPECT_LT((result.output.em_post - data.truth.em_post).norm(), 1e-8);
    EXPECT_LT((result.output.opt_post - data.truth.opt_post).norm(), 1e-8);
    ASSERT_EQ(result.output.c_expected.size(), data.truth.c_expected.size());
    for (size_t k = 0; k < data.truth.c_expected.size(); ++k) {
      EXPECT_LT((result.output.c_expected[k].points() -
                 data.truth.c_expected[k].points())
                    .norm(),
                1e-8);
    }
  }
}

TEST(Pa1Pipeline, OpticalPostNeedsTheCalbodysEmBaseMarkers) {
  // The seed report's bug: taking the EM base frame from the first frame's
  // centroid of D instead of the calbody's d. With an EM base that moves
  // between frames, that frame is not the EM base frame and the post is off.
  Rng rng(43);
  const Pa1Dataset data = GeneratePa1Dataset(Pa1Scenario{}, &rng);
  std::vector<PointCloud> wrong_frames;
  const PointCloud first_centered = data.optpivot[0].em_base_optical.Centered();
  for (const OptFrame& frame : data.optpivot) {
    const Rigid3 f_d = Register(RegistrationMethod::kHorn, first_centered,
                                frame.em_base_optical);
    wrong_frames.push_back(frame.probe_optical.Transformed(f_d.inverse()));
  }
  const PivotResult wrong =
      CalibrateMarkerPivot(wrong_frames, RegistrationMethod::kHorn);
  const PivotResult right =
      CalibrateMarkerPivot(OpticalProbeInEmBase(data.calbody, data.optpivot,
                                                RegistrationMethod::kHorn),
                           RegistrationMethod::kHorn);
  EXPECT_LT((right.post - data.truth.opt_post).norm(), 1e-8);
  EXPECT_GT((wrong.post - data.truth.opt_post).norm(), 50.0);
}

TEST(Pa1Pipeline, DistortionOptionWritesTheCorrectedEmPostAndReportsIt) {
  Rng rng(45);
  Pa1Dataset data = GeneratePa1Dataset(Pa1Scenario{}, &rng);
  const Box3 box = BoundingBox(data.truth.c_expected);
  DistortEmMeasurements(RandomPolynomialDistortion(
                            (box.min + box.max) / 2.0,
                            (box.max - box.min).maxCoeff() / 2.0, 3, 3.0, &rng),
                        0.05, &rng, &data);
  const Pa1Result plain = RunPa1(InputOf(data));
  EXPECT_FALSE(plain.distortion);
  EXPECT_FALSE(plain.corrected_em_pivot);

  Pa1Options options;
  options.distortion.emplace();
  const Pa1Result result = RunPa1(InputOf(data), options);
  ASSERT_TRUE(result.distortion && result.corrected_em_pivot);
  // The uncorrected pivot, the optical pivot and C_expected are as without
  // the correction; output1 holds the corrected EM post.
  EXPECT_EQ(result.em_pivot.post, plain.em_pivot.post);
  EXPECT_EQ(result.output.opt_post, plain.output.opt_post);
  EXPECT_EQ(result.output.em_post, result.corrected_em_pivot->post);
  EXPECT_GE(result.distortion->fit.degree, 2);
  EXPECT_LT((result.output.em_post - data.truth.em_post).norm(),
            0.5 * (plain.output.em_post - data.truth.em_post).norm());
  // The same correction as the stage on its own, with its extrapolation
  // counts: every EM pivot marker counted, some outside the calibration box.
  const EmCorrection stage =
      CorrectEmPivot(data.calbody, data.calreadings, data.empivot.frames,
                     RegistrationMethod::kHorn);
  const CorrectedFrames& corrected = result.distortion->empivot;
  EXPECT_EQ(corrected.num_points, stage.empivot.num_points);
  EXPECT_EQ(corrected.num_outside, stage.empivot.num_outside);
  EXPECT_EQ(corrected.frames[0].points(), stage.empivot.frames[0].points());
  EXPECT_EQ(corrected.num_points,
            data.empivot.frames.size() * data.empivot.frames[0].size());
  EXPECT_GT(corrected.num_outside, 0);
  EXPECT_GT(corrected.max_outside_mm, 0.0);
}

TEST(Pa1Pipeline, ReadRefusesMismatchedMarkerCounts) {
  Rng rng(44);
  Pa1Dataset data = GeneratePa1Dataset(Pa1Scenario{}, &rng);
  TempDir dir;
  const std::string root = dir.path() + "/s";
  Eigen::Matrix3Xd fewer = data.calbody.object_em.points().leftCols(20);
  data.calbody.object_em = PointCloud(fewer);
  WriteCalBody(root + "-calbody.txt", data.calbody);
  WriteCalReadings(root + "-calreadings.txt", data.calreadings);
  WriteEmPivot(root + "-empivot.txt", data.empivot);
  WriteOptPivot(root + "-optpivot.txt", data.optpivot);
  EXPECT_THAT([&] { ReadPa1Input(root); },
              testing::ThrowsMessage<InputError>(testing::HasSubstr(
                  "calreadings.txt:1: inconsistent data set: N_C is 27 but the "
                  "calbody's is 20")));
}

}  // namespace
}  // namespace ciscal
