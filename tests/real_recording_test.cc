// The honesty goal on the shared real recording (scikit-surgery's
// 1151 NDI poses): split into contiguous halves and quarters, the parts'
// posts scatter about as much as their own claimed sigmas allow. Skipped
// without the shared data.

#include <gtest/gtest.h>

#include <cstdlib>
#include <functional>
#include <string>

#include "ciscal/core/pose_io.h"
#include "ciscal/solvers/estimators/pivot_robust.h"
#include "ciscal/solvers/methods/pivot_methods.h"
#include "ciscal/solvers/pivot/pivot_types.h"
#include "ciscal/solvers/uncertainty/pivot_correlated_covariance.h"
#include "ciscal/solvers/uncertainty/pose_metric_check.h"
#include "ciscal/solvers/uncertainty/split_consistency.h"
#include "ciscal/solvers/uncertainty/tracker_error_model.h"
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
  TrackerErrorModel tracker;
  tracker.accuracy_mm = TrackerAccuracyMm("polaris_spectra");
  const std::vector<std::pair<std::string, PoseCalibration>> methods = {
      {"closed form",
       [](const std::vector<Rigid3>& p) {
         return std::make_pair(
             EstimatePivotFromPoses(FindPivotMethod("algebraic"), p),
             LossOptions{});
       }},
      {"robust default",  // as pivot_app runs it: told the tracker
       [&tracker](const std::vector<Rigid3>& p) {
         RobustPivotOptions options;
         options.tracker = tracker;
         const RobustPivotEstimate r = EstimatePivotRobustFromPoses(p, options);
         return std::make_pair(r.estimate, r.loss);
       }},
      {"pose cauchy 1 mm",
       [](const std::vector<Rigid3>& p) {
         PivotCalibrationOptions options;
         options.refine.loss = {LossType::kCauchy, 1.0, 1.0};
         return std::make_pair(
             EstimatePivotFromPoses(FindPivotMethod("pose"), p, options),
             options.refine.loss);
       }},
  };
  for (const auto& [name, solve] : methods) {
    for (int parts : {2, 4}) {
      SCOPED_TRACE(name + ", " + std::to_string(parts) + " parts");
      const SplitScatters s =
          SplitScattersOf(CalibrateParts(poses_, parts, solve, tracker));
      EXPECT_GE(s.within, 0.5);
      // The weighted default takes the post from the positions, which the
      // tracker's field moves alike within a part and differently between
      // parts: its within-recording part alone is 2.2 times too small over
      // the quarters, its total (the headline) is not.
      if (name != "robust default") {
        EXPECT_LE(s.within, 2.0);
      }
      EXPECT_GE(s.total, 0.5);
      EXPECT_LE(s.total, 2.0);
      EXPECT_LE(s.total, s.within);
      // What independent-frame sigmas claim: 4.5-13 times too little.
      EXPECT_GT(s.iid, 4.0);
    }
  }
}

// The weighted default and the isotropic fit (which agrees with the closed
// form and scikit-surgery) disagree by 5.7 mm, far beyond what either's
// errors allow: the check rejects the weighting, and the headline region
// then holds the closed form's (scikit-surgery's) post and tip.
TEST_F(RealRecording, WeightingCheckRejectsAndTheRegionHoldsThePeersAnswer) {
  PivotCalibrationOptions options;
  options.robust.auto_scale = true;
  options.refine.loss = {LossType::kArctan, 1.0, 1.0};
  options.tracker.accuracy_mm = TrackerAccuracyMm("polaris_spectra");
  const PivotEstimate robust =
      EstimatePivotFromPoses(FindPivotMethod("robust_pose"), poses_, options);
  const PoseMetricCheck& check = robust.metric_check;
  ASSERT_TRUE(check.done);
  EXPECT_TRUE(check.rejected);
  EXPECT_LT(check.p_value, 1e-6);
  EXPECT_GT(check.post_difference_mm.norm(), 4.0);
  const PivotEstimate closed =
      EstimatePivotFromPoses(FindPivotMethod("algebraic"), poses_);
  const HonestUncertainty& honest = robust.honest;
  ASSERT_TRUE(honest.valid);
  EXPECT_LT(
      MahalanobisSquared(honest.post, closed.pivot.post - robust.pivot.post),
      honest.total.quantile_95);
  EXPECT_LT(MahalanobisSquared(honest.tip, closed.pivot.tip - robust.pivot.tip),
            honest.total.tip_quantile_95);
  // Without the model error the closed form lies far outside.
  const CorrelatedPivotUncertainty without = AddTrackerError(
      PoseModelCorrelatedUncertainty(poses_, robust, robust.robust.loss),
      TrackerErrorCovariance(poses_, robust, robust.robust.loss,
                             options.tracker));
  EXPECT_GT(
      MahalanobisSquared(without.post, closed.pivot.post - robust.pivot.post),
      3.0 * without.quantile_95);
}

TEST_F(RealRecording, AboutFiftyIndependentFrames) {
  const PivotEstimate closed =
      EstimatePivotFromPoses(FindPivotMethod("algebraic"), poses_);
  const CorrelatedPivotUncertainty hac =
      PoseModelCorrelatedUncertainty(poses_, closed, LossOptions{});
  EXPECT_GT(hac.lag1_autocorrelation, 0.9);
  EXPECT_GT(hac.effective_frames, 20.0);
  EXPECT_LT(hac.effective_frames, 120.0);
}

}  // namespace
}  // namespace ciscal
