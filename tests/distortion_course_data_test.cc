// The EM distortion correction on the course's debug sets (shared/data/pa1):
// sets c and e are distorted (reference-notes.md), a, b and d are not.

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "ciscal/core/pa1_io.h"
#include "ciscal/pa1/pa1_pipeline.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

struct EmPosts {
  Vec3 uncorrected;
  Vec3 corrected;
  Vec3 truth;
};

EmPosts CorrectCourseSet(const std::string& name) {
  const std::string root = CourseDataDir() + "/pa1-debug-" + name;
  const Pa1Input input = ReadPa1Input(root);
  const Auxiliary auxiliary = ReadAuxiliary(root + "-auxilliary1.txt");
  Pa1Options options;
  options.distortion.emplace();
  const Pa1Result result = RunPa1(input, options);
  const DistortionFit& fit = result.distortion->fit;
  const CorrectedFrames& corrected = result.distortion->empivot;
  EmPosts posts{result.em_pivot.post, result.corrected_em_pivot->post,
                auxiliary.em_post_actual.value()};
  std::printf(
      "set %s: degree %d ridge %.0e, C RMS %.4f -> fit %.4f, cv %.4f mm; EM "
      "post vs true %.4f -> %.4f mm (%d of %d markers outside, up to %.1f "
      "mm)\n",
      name.c_str(), fit.degree, fit.ridge, fit.uncorrected_rms_mm,
      fit.fit_rms_mm, fit.cv_rms_mm, (posts.uncorrected - posts.truth).norm(),
      (posts.corrected - posts.truth).norm(), corrected.num_outside,
      corrected.num_points, corrected.max_outside_mm);
  return posts;
}

class DistortionCourseTest : public testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (CourseDataDir().empty()) {
      GTEST_SKIP() << "course data not found (CISCAL_DATA_DIR)";
    }
  }
};

using DistortedSet = DistortionCourseTest;
using UndistortedSet = DistortionCourseTest;

TEST_P(DistortedSet, CorrectedEmPostIsWithinOneMillimetreOfTheTruth) {
  const EmPosts posts = CorrectCourseSet(GetParam());
  // Uncorrected the course's own estimate misses by 3.4 (c) and 4.6 mm (e).
  EXPECT_GT((posts.uncorrected - posts.truth).norm(), 3.0);
  EXPECT_LT((posts.corrected - posts.truth).norm(), 1.0);
}

TEST_P(UndistortedSet, CorrectionMovesTheEmPostByLessThanTwentiethMm) {
  const EmPosts posts = CorrectCourseSet(GetParam());
  EXPECT_LT((posts.corrected - posts.uncorrected).norm(), 0.05);
}

INSTANTIATE_TEST_SUITE_P(Course, DistortedSet, testing::Values("c", "e"));
INSTANTIATE_TEST_SUITE_P(Course, UndistortedSet,
                         testing::Values("a", "b", "d"));

}  // namespace
}  // namespace ciscal
