#ifndef CISCAL_SOLVERS_LANDMARK_DIGITIZATION_H_
#define CISCAL_SOLVERS_LANDMARK_DIGITIZATION_H_

#include <string>
#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/digitization/multi_pivot.h"
#include "ciscal/solvers/digitization/pivot_episodes.h"
#include "ciscal/solvers/pivot/pivot_types.h"

namespace ciscal {

// Landmark digitizing from one recording: the one entry point
// that pivot_app --pivots, the tests and the benchmark call.
//   1. the tip: given, or seeded from windows that pivot (SeedPivotTip);
//   2. episodes (SegmentPivotEpisodes) for that tip and its noise;
//   3. one tip and a post per episode, jointly (SolveMultiPivot) on every
//      frame of the episodes, their slips included: the robust loss, not
//      the gate, decides which frames count (the gate, a Gaussian radius,
//      cuts the heavier tails of real tip errors; the loss only
//      down-weights them);
//   4. the same-post rule: episode j is on the same point as an earlier
//      post (in order of first visit) whose first episode a has its post
//      within the gate (the segmentation's own "same point": the tip stayed
//      within it), |d| <= gate, or within what the noise allows,
//        d^T (C_jj + C_aa - C_ja - C_aj)^-1 d <= chi2_3^-1(same_post_quantile),
//      d = q_j - q_a, C the joint covariance of step 3 (correlation-aware,
//      the shared tip's error included); else it is a new post. Landmarks
//      closer than the gate cannot be told apart;
//   5. one tip and all posts jointly, episodes of one post sharing it.
// Steps 2-5 run again with the tip and noise of step 5 (the seed's tip
// error moves the tip positions the gate judges by). With the marker model
// the episodes and posts are those of the pose model on the frames' poses
// (registered from the markers), and step 5 runs once more on the markers
// (SolveMultiPivotMarkers, ciscal/solvers/digitization/multi_pivot_markers.h).
//
// The models, one table (landmark_digitization.cc): "pose" and "markers".
enum class DigitizationModel { kPose, kMarkers };
struct DigitizationModelInfo {
  DigitizationModel model;
  const char* name;         // pivot_app --model
  const char* method;       // the JSON's "method"
  const char* description;  // what the text report says it solved
};
const DigitizationModelInfo& DigitizationModelOf(DigitizationModel model);
// Throws InputError naming the valid names.
DigitizationModel ParseDigitizationModel(const std::string& name);

struct DigitizationOptions {
  PivotEpisodeOptions episodes;
  MultiPivotOptions solve;  // solve.known_tip: just digitize the posts
  double same_post_quantile = 0.999;
  int required_posts = 0;  // 0: as found; N: exactly N or InputError
  // kMarkers needs the frames' markers and takes no known tip.
  DigitizationModel model = DigitizationModel::kPose;

  void Validate() const;  // throws InputError
};

struct LandmarkDigitization {
  MultiPivotEstimate estimate;  // tip and posts, in order of first visit
  PivotSegmentation segmentation;
  std::vector<int> post_of_episode;
  PivotTipSeed seed;  // windows' tip (not used when the tip was given)
};

// `frames`: the markers of each pose, for the marker model (else unused).
// Throws InputError when no episode is found, when required_posts is set
// and a different number of posts is found, and on what SolveMultiPivot
// (or SolveMultiPivotMarkers) refuses.
LandmarkDigitization DigitizeLandmarks(
    const std::vector<Rigid3>& poses, const DigitizationOptions& options,
    const std::vector<PointCloud>& frames = {});

// The baseline the joint solve is measured against: one episode's frames
// (first to last, slips included) calibrated alone by the model's
// single-post robust method (robust_pose; robust_markers on `frames`), the
// tip in the tool frame of `poses` (MoveTipToToolFrame).
PivotEstimate CalibrateOneEpisode(const std::vector<Rigid3>& poses,
                                  const std::vector<PointCloud>& frames,
                                  const PivotEpisode& episode,
                                  DigitizationModel model,
                                  const PivotCalibrationOptions& options);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_LANDMARK_DIGITIZATION_H_
