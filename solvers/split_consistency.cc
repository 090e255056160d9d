#include "solvers/split_consistency.h"

#include <glog/logging.h>

#include <cmath>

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

}  // namespace ciscal
