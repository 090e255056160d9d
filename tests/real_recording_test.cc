// The honesty goal of issue 11 on the shared real recording (scikit-surgery's
// 1151 NDI poses): split into contiguous halves and quarters, the parts'
// posts scatter about as much as their own claimed sigmas allow. Skipped
// without the shared data.

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "core/pose_io.h"
#include "solvers/pivot_correlated_covariance.h"
#include "solvers/pivot_estimate.h"
#include "solvers/split_consistency.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

// $CISCAL_DATA_DIR/../real/sksurgery-pivot-1151, or the shared folder beside
// the project; empty when missing.
std::string RealRecordingDir() {
  const char* env = std::getenv("CISCAL_DATA_DIR");
  const std::string dir =
      env != nullptr ? std::string(env) + "/../real/sksurgery-pivot-1151"
                     : CISCAL_REAL_RECORDING_DEFAULT;
  return PathExists(dir) ? dir : "";
}

struct Scatter {
  double iid = 0.0;
  double honest = 0.0;
};

Scatter SplitScatterOf(const std::vector<Rigid3>& poses, int num_parts,
                       PivotMethod method, const LossOptions& loss) {
  std::vector<Vec3> posts, iid, honest;
  for (const auto& [begin, end] : ContiguousParts(poses.size(), num_parts)) {
    const std::vector<Rigid3> part(poses.begin() + begin, poses.begin() + end);
    RefineOptions refine;
    refine.loss = loss;
    const PivotEstimate estimate = EstimatePivotFromPoses(part, method, refine);
    const CorrelatedPivotUncertainty hac = PoseModelCorrelatedUncertainty(
        part, estimate,
        method == PivotMethod::kAlgebraic ? LossOptions{} : loss);
    posts.push_back(estimate.pivot.post);
    iid.push_back(estimate.post.sigma_mm);
    honest.push_back(hac.post.sigma_mm);
  }
  return {SplitScatter(posts, iid), SplitScatter(posts, honest)};
}

class RealRecording : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = RealRecordingDir();
    if (dir_.empty()) GTEST_SKIP() << "shared real recording not found";
    poses_ = ReadPoseRecording(dir_).poses;
    ASSERT_EQ(poses_.size(), 1151u);
  }
  std::string dir_;
  std::vector<Rigid3> poses_;
};

TEST_F(RealRecording, PartsScatterAsTheirHonestSigmasAllow) {
  struct Case {
    PivotMethod method;
    LossOptions loss;
  };
  for (const Case& c :
       {Case{PivotMethod::kAlgebraic, {}}, Case{PivotMethod::kPose, {}},
        Case{PivotMethod::kPose, {"cauchy", 1.0, 1.0}},
        Case{PivotMethod::kPose, {"cauchy", 5.0, 1.0}}}) {
    for (int parts : {2, 4}) {
      SCOPED_TRACE(std::string(PivotMethodName(c.method)) + " " + c.loss.name +
                   " " + std::to_string(c.loss.scale_mm) + " mm, " +
                   std::to_string(parts) + " parts");
      const Scatter s = SplitScatterOf(poses_, parts, c.method, c.loss);
      EXPECT_GE(s.honest, 0.5);
      EXPECT_LE(s.honest, 2.0);
      // What independent-frame sigmas claim: 4.5-13 times too little.
      EXPECT_GT(s.iid, 4.0);
    }
  }
}

TEST_F(RealRecording, AboutFiftyIndependentFrames) {
  const PivotEstimate closed =
      EstimatePivotFromPoses(poses_, PivotMethod::kAlgebraic);
  const CorrelatedPivotUncertainty hac =
      PoseModelCorrelatedUncertainty(poses_, closed, LossOptions{});
  EXPECT_GT(hac.lag1_autocorrelation, 0.9);
  EXPECT_GT(hac.effective_frames, 20.0);
  EXPECT_LT(hac.effective_frames, 120.0);
}

}  // namespace
}  // namespace ciscal
