#include "ciscal/solvers/pivot/pose_spread.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace ciscal {
namespace {

// The farthest pair of a point set under a score to maximise, by branch and
// bound: a k-d tree over the points, then a dual-tree descent over pairs of
// nodes that skips each pair of nodes whose upper bound on the score cannot
// beat the best pair found so far by more than the metric's tolerance. With
// zero tolerance the result is exact: a pair of nodes is skipped only when
// its bound, lowered by a margin covering the rounding of bound and score, is
// below the best score, so every pair that could raise the maximum is
// scored, with the expression MeasurePoseSpreadAllPairs uses.
//
// `Metric` provides, for points of `kDim` coordinates:
//   Embed(pose, x)             the point of a pose;
//   Score(a, b)                the pair's score (symmetric in a and b);
//   Bound(lo_a, hi_a, lo_b, hi_b)  an upper bound of Score over two boxes;
//   Needed(best)               the bound a pair of nodes must reach to be
//                              searched: best minus the rounding margin, or
//                              more where a tolerance applies.
template <typename Metric>
class FarthestPair {
 public:
  static constexpr int kDim = Metric::kDim;

  explicit FarthestPair(const std::vector<Rigid3>& poses) : poses_(poses) {
    const int n = static_cast<int>(poses.size());
    order_.resize(n);
    std::iota(order_.begin(), order_.end(), 0);
    std::vector<double> coords(static_cast<size_t>(n) * kDim);
    for (int i = 0; i < n; ++i) Metric::Embed(poses[i], &coords[i * kDim]);
    nodes_.reserve(2 * n / kLeafSize + 2);
    if (n > 0) Build(coords, 0, n);
  }

  // The largest Score over pairs of distinct poses (-infinity for fewer
  // than two).
  double Max() {
    const int n = static_cast<int>(order_.size());
    if (n < 2) return -HUGE_VAL;
    // A good first guess makes the bound prune early: the farthest point
    // from a point, then the farthest from that one, twice.
    int a = 0;
    best_ = -HUGE_VAL;
    for (int round = 0; round < 3; ++round) {
      int farthest = a;
      double far_score = -HUGE_VAL;
      for (int j = 0; j < n; ++j) {
        if (j == a) continue;
        const double s = Metric::Score(poses_[a], poses_[j]);
        if (s > far_score) far_score = s, farthest = j;
      }
      best_ = std::max(best_, far_score);
      a = farthest;
    }
    needed_ = Metric::Needed(best_);
    Search(0, 0);
    return best_;
  }

 private:
  static constexpr int kLeafSize = 16;

  struct Node {
    std::array<double, kDim> lo, hi;
    int begin, end;  // positions in tree order
    int left = -1;   // children (both or neither)
    int right = -1;
  };

  // Builds the node over order_[begin, end) and returns its index.
  int Build(const std::vector<double>& coords, int begin, int end) {
    const int index = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    Node node;
    node.begin = begin;
    node.end = end;
    node.lo.fill(HUGE_VAL);
    node.hi.fill(-HUGE_VAL);
    for (int p = begin; p < end; ++p) {
      const double* x = &coords[order_[p] * kDim];
      for (int d = 0; d < kDim; ++d) {
        node.lo[d] = std::min(node.lo[d], x[d]);
        node.hi[d] = std::max(node.hi[d], x[d]);
      }
    }
    if (end - begin > kLeafSize) {
      int axis = 0;
      for (int d = 1; d < kDim; ++d) {
        if (node.hi[d] - node.lo[d] > node.hi[axis] - node.lo[axis]) axis = d;
      }
      const int middle = begin + (end - begin) / 2;
      std::nth_element(order_.begin() + begin, order_.begin() + middle,
                       order_.begin() + end, [&](int i, int j) {
                         return coords[i * kDim + axis] <
                                coords[j * kDim + axis];
                       });
      node.left = Build(coords, begin, middle);
      node.right = Build(coords, middle, end);
    }
    nodes_[index] = node;
    return index;
  }

  double Bound(const Node& a, const Node& b) const {
    return Metric::Bound(a.lo.data(), a.hi.data(), b.lo.data(), b.hi.data());
  }

  // The pairs (p, q), p in node a, q in node b, p before q in tree order:
  // each unordered pair once.
  void Search(int a_index, int b_index) {
    const Node& a = nodes_[a_index];
    const Node& b = nodes_[b_index];
    if (a.begin >= b.end - 1 || Bound(a, b) < needed_) return;
    const bool a_leaf = a.left < 0, b_leaf = b.left < 0;
    if (a_leaf && b_leaf) {
      for (int p = a.begin; p < a.end; ++p) {
        const Rigid3& pose = poses_[order_[p]];
        for (int q = std::max(b.begin, p + 1); q < b.end; ++q) {
          const double s = Metric::Score(pose, poses_[order_[q]]);
          if (s > best_) best_ = s, needed_ = Metric::Needed(best_);
        }
      }
      return;
    }
    // Split the larger node; the more promising half first, so that the
    // other is pruned more.
    const bool split_a =
        !a_leaf && (b_leaf || a.end - a.begin >= b.end - b.begin);
    const Node& split = split_a ? a : b;
    int first = split.left, second = split.right;
    const Node& other = split_a ? b : a;
    if (Bound(nodes_[second], other) > Bound(nodes_[first], other)) {
      std::swap(first, second);
    }
    if (split_a) {
      Search(first, b_index);
      Search(second, b_index);
    } else {
      Search(a_index, first);
      Search(a_index, second);
    }
  }

  const std::vector<Rigid3>& poses_;
  std::vector<int> order_;  // tree position -> pose index
  std::vector<Node> nodes_;
  double best_ = -HUGE_VAL;
  double needed_ = -HUGE_VAL;
};

// The spreads from the largest scores (-infinity for fewer than two poses).
double RotationDeg(double max_score) {
  const double min_trace = std::min(3.0, -max_score);
  const double c = std::clamp((min_trace - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c) * 180.0 / M_PI;
}

double TranslationMm(double max_score) {
  return std::sqrt(std::max(0.0, max_score));
}

// Orientations as the 9 entries of R; Score = -trace(R_a^T R_b), the
// smallest trace being the largest angle. Over two boxes, -sum_k x_k y_k is
// at most sum_k of the largest -x_k y_k over the boxes' corners. Each entry
// is at most ~1, so the rounding of both sums stays below 1e-14 absolute.
//
// Tolerance: every rotation set near 180 degrees has, for each R_i, a whole
// 2-sphere of rotations at 180 degrees from it (the half-turns R_i Rot(u,
// pi), any axis u), and a recording spun all round about the tool axis cuts
// through it, so that no bound prunes the pairs near it: an exact search
// took 58 s on 10^5 uniform random rotations. Once the best pair found
// exceeds kApproximateFromDeg, nodes are skipped unless they may beat it by
// more than kToleranceDeg, and the search stops when the best is within
// kToleranceDeg of 180. So the result r satisfies
//   r = max angle                       when max angle < kApproximateFromDeg,
//   max angle - kToleranceDeg <= r <= max angle     otherwise,
// because a skipped pair's angle is at most the best's at that time plus
// kToleranceDeg, and the best only grows. Any check against a threshold
// below kApproximateFromDeg - kToleranceDeg (15 degrees: PLUS) is therefore
// decided exactly.
struct RotationMetric {
  static constexpr int kDim = 9;
  static constexpr double kSlack = 1e-12;
  static constexpr double kApproximateFromDeg = kRotationSpreadExactBelowDeg;
  static constexpr double kToleranceDeg = kRotationSpreadToleranceDeg;
  static void Embed(const Rigid3& pose, double* x) {
    Eigen::Map<Eigen::Matrix3d> entries(x);
    entries = pose.linear();
  }
  static double Score(const Rigid3& a, const Rigid3& b) {
    return -(a.linear().cwiseProduct(b.linear())).sum();
  }
  static double Bound(const double* lo_a, const double* hi_a,
                      const double* lo_b, const double* hi_b) {
    double bound = 0.0;
    for (int k = 0; k < kDim; ++k) {
      bound += std::max(std::max(-lo_a[k] * lo_b[k], -lo_a[k] * hi_b[k]),
                        std::max(-hi_a[k] * lo_b[k], -hi_a[k] * hi_b[k]));
    }
    return bound;
  }
  static double Needed(double best) {
    const double margin = kSlack * (1.0 + std::fabs(best));
    const double angle = RotationDeg(best);
    if (angle < kApproximateFromDeg) return best - margin;
    if (angle + kToleranceDeg >= 180.0) return HUGE_VAL;
    // The score of a pair at angle + kToleranceDeg: -trace = -(1 + 2 cos).
    return -(1.0 + 2.0 * std::cos((angle + kToleranceDeg) * M_PI / 180.0)) -
           margin;
  }
};

// Positions; Score = |t_a - t_b|^2, over two boxes at most the sum over
// coordinates of the largest squared difference. All terms are
// non-negative, so rounding is relative to the result. Exact (no tolerance).
// A pivot's positions lie on a cap of the sphere about the post, whose
// farthest pairs sit on its rim: 10^6 frames took 160 pair scores. Positions
// covering a whole sphere (impossible while pivoting on a post) are the slow
// case: every point then has a near-antipode, the bound is loose by the
// leaves' size, and the work grows as N^1.5 (10^6 points: 54 s).
struct TranslationMetric {
  static constexpr int kDim = 3;
  static constexpr double kSlack = 1e-12;
  static void Embed(const Rigid3& pose, double* x) {
    Eigen::Map<Vec3> position(x);
    position = pose.translation();
  }
  static double Score(const Rigid3& a, const Rigid3& b) {
    return (a.translation() - b.translation()).squaredNorm();
  }
  static double Bound(const double* lo_a, const double* hi_a,
                      const double* lo_b, const double* hi_b) {
    double bound = 0.0;
    for (int k = 0; k < kDim; ++k) {
      const double d = std::max(hi_a[k] - lo_b[k], hi_b[k] - lo_a[k]);
      bound += d * d;
    }
    return bound;
  }
  static double Needed(double best) {
    return best - kSlack * (1.0 + std::fabs(best));
  }
};

}  // namespace

double MaxRotationAngleDeg(const std::vector<Rigid3>& poses) {
  return RotationDeg(FarthestPair<RotationMetric>(poses).Max());
}

double MaxTranslationDistanceMm(const std::vector<Rigid3>& poses) {
  return TranslationMm(FarthestPair<TranslationMetric>(poses).Max());
}

PoseSpread MeasurePoseSpread(const std::vector<Rigid3>& poses) {
  PoseSpread spread;
  spread.rotation_deg = MaxRotationAngleDeg(poses);
  spread.translation_mm = MaxTranslationDistanceMm(poses);
  return spread;
}

PoseSpread MeasurePoseSpreadAllPairs(const std::vector<Rigid3>& poses) {
  double max_rotation = -HUGE_VAL, max_translation = -HUGE_VAL;
  for (size_t i = 0; i < poses.size(); ++i) {
    for (size_t j = i + 1; j < poses.size(); ++j) {
      max_rotation =
          std::max(max_rotation, RotationMetric::Score(poses[i], poses[j]));
      max_translation = std::max(max_translation,
                                 TranslationMetric::Score(poses[i], poses[j]));
    }
  }
  return {RotationDeg(max_rotation), TranslationMm(max_translation)};
}

}  // namespace ciscal
