#include "ciscal/solvers/estimators/pivot_sksurgery_ransac.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>

#include "ciscal/core/error.h"

namespace ciscal {
namespace {

// scikit-surgery's rank check: singular values below this count as zero.
constexpr double kRankThreshold = 0.01;

struct Model {
  Vec3 tip;
  Vec3 post;
};

// pivot_calibration_aos on the listed frames: SVD of the stacked
// [R_k  -I] [tip; post] = -p_k; nothing when its rank is below 6.
std::optional<Model> AlgebraicOneStep(const std::vector<Rigid3>& poses,
                                      const std::vector<int>& frames) {
  const int n = static_cast<int>(frames.size());
  Eigen::MatrixXd a(3 * n, 6);
  Eigen::VectorXd b(3 * n);
  for (int i = 0; i < n; ++i) {
    const Rigid3& pose = poses[frames[i]];
    a.block<3, 3>(3 * i, 0) = pose.linear();
    a.block<3, 3>(3 * i, 3) = -Eigen::Matrix3d::Identity();
    b.segment<3>(3 * i) = -pose.translation();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(
      a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  if (svd.singularValues().minCoeff() < kRankThreshold) return std::nullopt;
  const Eigen::VectorXd x = svd.solve(b);
  return Model{x.head<3>(), x.tail<3>()};
}

// random.sample(range(n), 3)'s role: 3 distinct indices, uniform.
std::vector<int> DrawThree(int n, std::mt19937_64* rng) {
  const uint64_t limit = std::numeric_limits<uint64_t>::max() -
                         std::numeric_limits<uint64_t>::max() % n;
  std::vector<int> sample;
  while (sample.size() < 3) {
    uint64_t x;
    do {
      x = (*rng)();
    } while (x >= limit);
    const int index = static_cast<int>(x % n);
    if (std::find(sample.begin(), sample.end(), index) == sample.end()) {
      sample.push_back(index);
    }
  }
  return sample;
}

}  // namespace

SksurgeryRansacResult SolvePivotSksurgeryRansac(
    const std::vector<Rigid3>& poses, const SksurgeryRansacOptions& options) {
  if (options.iterations < 1) {
    throw InputError("scikit-surgery RANSAC: iterations must be >= 1");
  }
  if (!(options.threshold_mm >= 0.0)) {
    throw InputError("scikit-surgery RANSAC: the threshold must be >= 0 mm");
  }
  if (!(options.consensus_fraction >= 0.0 &&
        options.consensus_fraction <= 1.0)) {
    throw InputError(
        "scikit-surgery RANSAC: the consensus fraction must lie in [0, 1]");
  }
  const int n = static_cast<int>(poses.size());
  if (n < 3) {
    throw InputError("scikit-surgery RANSAC needs at least 3 frames, got " +
                     std::to_string(n));
  }
  std::mt19937_64 rng(options.seed);
  SksurgeryRansacResult result;
  std::optional<Model> best;
  int best_count = -1;
  for (int round = 0; round < options.iterations; ++round) {
    const std::optional<Model> model =
        AlgebraicOneStep(poses, DrawThree(n, &rng));
    if (!model) {
      ++result.skipped_rounds;
      continue;
    }
    std::vector<int> inliers;
    for (int k = 0; k < n; ++k) {
      if ((poses[k] * model->tip - model->post).norm() < options.threshold_mm) {
        inliers.push_back(k);
      }
    }
    const int count = static_cast<int>(inliers.size());
    if (static_cast<double>(count) / n > options.consensus_fraction &&
        count > best_count) {
      const std::optional<Model> refit = AlgebraicOneStep(poses, inliers);
      if (!refit) {
        throw InputError(
            "scikit-surgery RANSAC: the inliers' system has rank below 6");
      }
      best = refit;
      best_count = count;
      result.inlier_frames = inliers;
    }
  }
  if (!best) {
    throw InputError(
        "scikit-surgery RANSAC: failed to find a model (no round "
        "reached the consensus)");
  }
  result.pivot.tip = best->tip;
  result.pivot.post = best->post;
  ComputePivotResiduals(poses, &result.pivot);
  return result;
}

}  // namespace ciscal
