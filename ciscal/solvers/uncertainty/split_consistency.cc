#include "ciscal/solvers/uncertainty/split_consistency.h"

#include <glog/logging.h>

#include <cmath>
#include <tuple>

namespace ciscal {

std::vector<std::pair<int, int>> ContiguousParts(int num_frames,
                                                 int num_parts) {
  CHECK_GE(num_parts, 1);
  CHECK_GE(num_frames, num_parts);
  std::vector<std::pair<int, int>> parts;
  int begin = 0;
  for (int i = 0; i < num_parts; ++i) {
    const int size = num_frames / num_parts + (i < num_frames % num_parts);
    parts.emplace_back(begin, begin + size);
    begin += size;
  }
  return parts;
}

double SplitScatter(const std::vector<Vec3>& posts,
                    const std::vector<Vec3>& sigmas_mm) {
  const int num_parts = static_cast<int>(posts.size());
  CHECK_GE(num_parts, 2);
  CHECK_EQ(sigmas_mm.size(), posts.size());
  Vec3 weighted = Vec3::Zero(), weights = Vec3::Zero();
  for (int i = 0; i < num_parts; ++i) {
    CHECK((sigmas_mm[i].array() > 0.0).all()) << "sigma must be positive";
    const Vec3 w = sigmas_mm[i].cwiseAbs2().cwiseInverse();
    weighted += w.cwiseProduct(posts[i]);
    weights += w;
  }
  const Vec3 mean = weighted.cwiseQuotient(weights);
  double sum = 0.0;
  for (int i = 0; i < num_parts; ++i) {
    sum += (posts[i] - mean).cwiseQuotient(sigmas_mm[i]).squaredNorm();
  }
  return std::sqrt(sum / (3.0 * (num_parts - 1)));
}

std::vector<PartCalibration> CalibrateParts(const std::vector<Rigid3>& poses,
                                            int num_parts,
                                            const PoseCalibration& calibrate,
                                            const TrackerErrorModel& tracker) {
  std::vector<PartCalibration> parts;
  for (const auto& [begin, end] :
       ContiguousParts(static_cast<int>(poses.size()), num_parts)) {
    const std::vector<Rigid3> frames(poses.begin() + begin,
                                     poses.begin() + end);
    PartCalibration part;
    part.begin = begin;
    part.end = end;
    LossOptions loss;
    std::tie(part.estimate, loss) = calibrate(frames);
    part.estimate.poses = frames;
    part.honest =
        EstimateHonestUncertainty(part.estimate, false, {}, loss, tracker);
    parts.push_back(std::move(part));
  }
  return parts;
}

SplitScatters SplitScattersOf(const std::vector<PartCalibration>& parts) {
  std::vector<Vec3> posts, iid, within, total;
  for (const PartCalibration& part : parts) {
    posts.push_back(part.estimate.pivot.post);
    iid.push_back(part.estimate.post.sigma_mm);
    within.push_back(part.honest.within.post.sigma_mm);
    total.push_back(part.honest.post.sigma_mm);
  }
  return {SplitScatter(posts, iid), SplitScatter(posts, within),
          SplitScatter(posts, total)};
}

}  // namespace ciscal
