// The Ceres pivot refinements on the course's PA1 debug sets
// (shared/data/pa1): EM probe frames, and the optical probe mapped into EM
// base coordinates.

#include <gtest/gtest.h>

#include <cstdio>
#include <optional>
#include <ostream>
#include <string>

#include "ciscal/core/pa1_io.h"
#include "ciscal/pa1/pa1_pipeline.h"
#include "ciscal/solvers/methods/pivot_methods.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

struct CourseSet {
  std::string name;
  // How far (mm) a refined post may move from the algebraic one. On the
  // clean (a), EM-noise (b) and optical-jiggle (d) sets the residuals are a
  // few micrometres and every method lands within 0.002 mm of the algebraic
  // post (which matches output1 to its two printed decimals). On the
  // distorted sets (c, e) the EM residuals are 1.5 and 2.7 mm RMS and the
  // models weigh the distortion differently: the marker model moved the EM
  // post by 0.78 and 2.1 mm when this was written.
  double max_shift_mm;
};

// Names the set in test output instead of the struct's bytes.
void PrintTo(const CourseSet& set, std::ostream* os) { *os << set.name; }

class PivotCourseDataTest : public testing::TestWithParam<CourseSet> {};

void ExpectRefinementsNearAlgebraic(const std::string& label,
                                    const std::vector<PointCloud>& frames,
                                    const std::optional<Vec3>& true_post,
                                    double max_shift_mm) {
  const PivotEstimate algebraic =
      EstimatePivot(FindPivotMethod("algebraic"), frames);
  for (const char* method : {"pose", "markers"}) {
    for (const LossOptions& loss :
         {LossOptions{}, LossOptions{LossType::kHuber, 1.0, 1.0}}) {
      const char* loss_name = LossTypeToString(loss.type);
      SCOPED_TRACE(label + " " + method + " " + loss_name);
      PivotCalibrationOptions options;
      options.refine.loss = loss;
      const PivotEstimate refined =
          EstimatePivot(FindPivotMethod(method), frames, options);
      ASSERT_TRUE(refined.solver.usable) << refined.solver.report;
      const double shift = (refined.pivot.post - algebraic.pivot.post).norm();
      std::printf(
          "%s %-8s %-7s post shift %.4f mm, post sigma %.3f %.3f %.3f"
          " mm, rms %.3f mm, %zu rejected",
          label.c_str(), method, loss_name, shift, refined.post.sigma_mm[0],
          refined.post.sigma_mm[1], refined.post.sigma_mm[2],
          refined.pivot.rms_mm, refined.rejected_frames.size());
      if (true_post) {
        std::printf(", error vs auxiliary %.3f mm (algebraic %.3f)",
                    (refined.pivot.post - *true_post).norm(),
                    (algebraic.pivot.post - *true_post).norm());
      }
      std::printf("\n");
      EXPECT_LT(shift, max_shift_mm);
      EXPECT_TRUE(refined.post.valid);
      EXPECT_TRUE(refined.tip.valid);
    }
  }
}

TEST_P(PivotCourseDataTest, RefinedPostsStayNearTheAlgebraicOnes) {
  if (CourseDataDir().empty()) GTEST_SKIP() << "course data not found";
  const std::string root = CourseDataDir() + "/pa1-debug-" + GetParam().name;
  const Pa1Input input = ReadPa1Input(root);
  const Auxiliary truth = ReadAuxiliary(root + "-auxilliary1.txt");
  ExpectRefinementsNearAlgebraic(GetParam().name + " EM", input.empivot.frames,
                                 truth.em_post_actual, GetParam().max_shift_mm);
  ExpectRefinementsNearAlgebraic(
      GetParam().name + " optical",
      OpticalProbeInEmBase(input.calbody, input.optpivot,
                           RegistrationMethod::kHorn),
      truth.opt_post_actual, GetParam().max_shift_mm);
}

INSTANTIATE_TEST_SUITE_P(DebugSets, PivotCourseDataTest,
                         testing::Values(CourseSet{"a", 0.01},
                                         CourseSet{"b", 0.01},
                                         CourseSet{"c", 1.5},
                                         CourseSet{"d", 0.01},
                                         CourseSet{"e", 3.0}),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace ciscal
