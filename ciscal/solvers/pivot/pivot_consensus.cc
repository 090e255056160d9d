#include "ciscal/solvers/pivot/pivot_consensus.h"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

#include "ciscal/core/error.h"
#include "ciscal/solvers/pivot/pivot_normal_equations.h"

namespace ciscal {
namespace {

// Draws of a non-degenerate sample before the recording is refused.
constexpr int kMaxDraws = 1000;

struct Model {
  Vec3 tip = Vec3::Zero();
  Vec3 post = Vec3::Zero();
};

// Uniform indices in [0, n) from mt19937_64 by rejection, so that the
// sequence is the same on every standard library.
class FrameSampler {
 public:
  FrameSampler(uint64_t seed, int n) : rng_(seed), n_(n) {}

  std::array<int, 3> Draw() {
    std::array<int, 3> sample;
    for (int i = 0; i < 3; ++i) {
      do {
        sample[i] = Index();
      } while (std::find(sample.begin(), sample.begin() + i, sample[i]) !=
               sample.begin() + i);
    }
    return sample;
  }

 private:
  int Index() {
    const uint64_t range = static_cast<uint64_t>(n_);
    const uint64_t limit = std::numeric_limits<uint64_t>::max() -
                           std::numeric_limits<uint64_t>::max() % range;
    uint64_t x;
    do {
      x = rng_();
    } while (x >= limit);
    return static_cast<int>(x % range);
  }

  std::mt19937_64 rng_;
  int n_;
};

void SquaredResiduals(const std::vector<Rigid3>& poses, const Model& model,
                      std::vector<double>* squares) {
  squares->resize(poses.size());
  for (size_t k = 0; k < poses.size(); ++k) {
    (*squares)[k] = (poses[k] * model.tip - model.post).squaredNorm();
  }
}

double MsacScore(const std::vector<double>& squares, double threshold_mm) {
  const double cap = threshold_mm * threshold_mm;
  double score = 0.0;
  for (double s : squares) score += std::min(s, cap);
  return score;
}

// MedianScore(squares) < bound, without selecting the median: more than
// half of them (the median's rank) lie below the bound.
bool MedianBelow(const std::vector<double>& squares, double bound) {
  size_t below = 0;
  for (double s : squares) below += s < bound;
  return below > squares.size() / 2;
}

double MedianScore(std::vector<double>* scratch,
                   const std::vector<double>& squares) {
  *scratch = squares;
  const auto mid = scratch->begin() + scratch->size() / 2;
  std::nth_element(scratch->begin(), mid, scratch->end());
  return *mid;
}

std::vector<bool> InlierMask(const std::vector<double>& squares,
                             double threshold_mm) {
  std::vector<bool> mask(squares.size());
  for (size_t k = 0; k < squares.size(); ++k) {
    mask[k] = squares[k] <= threshold_mm * threshold_mm;
  }
  return mask;
}

// Least squares on the frames in `mask`; false with fewer than 3 of them or
// when they do not determine the tip.
bool FitOnFrames(const std::vector<Rigid3>& poses,
                 const std::vector<bool>& mask, Model* model) {
  PivotNormalEquations equations;
  int count = 0;
  for (size_t k = 0; k < poses.size(); ++k) {
    if (!mask[k]) continue;
    equations.Add(poses[k]);
    ++count;
  }
  return count >= 3 && equations.Solve(&model->tip, &model->post);
}

class Consensus {
 public:
  Consensus(const std::vector<Rigid3>& poses, const ConsensusOptions& options)
      : poses_(poses),
        options_(options),
        sampler_(options.seed, static_cast<int>(poses.size())) {
    const double half_angle =
        0.5 * options.min_sample_rotation_deg * M_PI / 180;
    min_curvature_ = std::pow(std::sin(half_angle), 2);
  }

  ConsensusResult Run() {
    const bool from_data = options_.threshold_mm <= 0.0;
    threshold_mm_ = options_.threshold_mm;
    const int bootstrap =
        from_data ? std::min(SamplesNeeded(0.5, options_.confidence),
                             options_.max_samples)
                  : 0;
    int needed = std::max(bootstrap, options_.min_samples);
    Model median_best;
    double median_best_score = std::numeric_limits<double>::infinity();
    double best_score = std::numeric_limits<double>::infinity();
    std::vector<double> squares, scratch;
    while (result_.samples < needed) {
      const Model model = DrawModel();
      ++result_.samples;
      SquaredResiduals(poses_, model, &squares);
      if (result_.samples <= bootstrap) {
        if (MedianBelow(squares, median_best_score)) {
          median_best_score = MedianScore(&scratch, squares);
          median_best = model;
        }
        if (result_.samples < bootstrap) continue;
        // The threshold from the least-median model, then its local
        // optimisation starts the MSAC search.
        noise_ = EstimatePoseNoise(poses_, median_best.tip, median_best.post);
        threshold_mm_ = noise_.Radius(options_.inlier_quantile);
        best_ = LocalOptimise(median_best, /*reestimate=*/true);
      } else {
        const double score = MsacScore(squares, threshold_mm_);
        if (score >= best_score) continue;
        const Model optimised = LocalOptimise(model, /*reestimate=*/false);
        SquaredResiduals(poses_, optimised, &scratch);
        best_ = MsacScore(scratch, threshold_mm_) < score ? optimised : model;
      }
      SquaredResiduals(poses_, best_, &squares);
      best_score = MsacScore(squares, threshold_mm_);
      const auto mask = InlierMask(squares, threshold_mm_);
      const double fraction =
          static_cast<double>(std::count(mask.begin(), mask.end(), true)) /
          poses_.size();
      needed = std::clamp(SamplesNeeded(fraction, options_.confidence),
                          std::max(bootstrap, options_.min_samples),
                          options_.max_samples);
    }
    // The final inlier set and (from the data) threshold settle together.
    best_ = LocalOptimise(best_, from_data);
    return Finish(from_data);
  }

 private:
  Model DrawModel() {
    for (int draw = 0; draw < kMaxDraws; ++draw) {
      const std::array<int, 3> sample = sampler_.Draw();
      PivotNormalEquations equations;
      for (int k : sample) equations.Add(poses_[k]);
      Model model;
      if (equations.Solve(&model.tip, &model.post, min_curvature_)) {
        return model;
      }
      ++result_.degenerate_samples;
    }
    throw InputError(
        "pivot consensus: " + std::to_string(kMaxDraws) +
        " random samples of 3 frames all rotated too little between them "
        "(each needs about " +
        std::to_string(options_.min_sample_rotation_deg) +
        " degrees about two axes); pivot the tool further");
  }

  // Refits on the inliers until the inlier set settles; with `reestimate`
  // the noise level and threshold are re-estimated from every refit.
  Model LocalOptimise(Model model, bool reestimate) {
    ++result_.local_optimisations;
    std::vector<double> squares;
    SquaredResiduals(poses_, model, &squares);
    std::vector<bool> mask = InlierMask(squares, threshold_mm_);
    for (int i = 0; i < options_.max_local_iterations; ++i) {
      Model refit;
      if (!FitOnFrames(poses_, mask, &refit)) break;
      model = refit;
      SquaredResiduals(poses_, model, &squares);
      if (reestimate) {
        noise_ = EstimatePoseNoise(poses_, model.tip, model.post, &noise_);
        threshold_mm_ = noise_.Radius(options_.inlier_quantile);
      }
      std::vector<bool> next = InlierMask(squares, threshold_mm_);
      if (next == mask) break;
      mask = std::move(next);
    }
    return model;
  }

  ConsensusResult Finish(bool from_data) {
    result_.pivot.tip = best_.tip;
    result_.pivot.post = best_.post;
    ComputePivotResiduals(poses_, &result_.pivot);
    std::vector<double> squares;
    SquaredResiduals(poses_, best_, &squares);
    if (!from_data) noise_ = EstimatePoseNoise(poses_, best_.tip, best_.post);
    result_.noise = noise_;
    result_.threshold_mm = threshold_mm_;
    result_.threshold_from_data = from_data;
    result_.inliers = InlierMask(squares, threshold_mm_);
    result_.num_inliers = static_cast<int>(
        std::count(result_.inliers.begin(), result_.inliers.end(), true));
    result_.inlier_fraction =
        static_cast<double>(result_.num_inliers) / poses_.size();
    result_.seed = options_.seed;
    if (result_.num_inliers < 3) {
      throw InputError("pivot consensus: the best model has " +
                       std::to_string(result_.num_inliers) +
                       " inlier frames, at least 3 are needed");
    }
    return result_;
  }

  const std::vector<Rigid3>& poses_;
  const ConsensusOptions& options_;
  FrameSampler sampler_;
  double min_curvature_ = 0.0;
  double threshold_mm_ = 0.0;
  NoiseScale noise_;
  Model best_;
  ConsensusResult result_;
};

}  // namespace

void ConsensusOptions::Validate() const {
  auto fail = [](const std::string& what) {
    throw InputError("consensus options: " + what);
  };
  if (!(confidence > 0.0 && confidence < 1.0)) {
    fail("confidence must lie in (0, 1)");
  }
  if (min_samples < 1) fail("min_samples must be >= 1");
  if (max_samples < min_samples) fail("max_samples must be >= min_samples");
  if (!(std::isfinite(threshold_mm) && threshold_mm >= 0.0)) {
    fail("threshold_mm must be >= 0 mm (0: from the data)");
  }
  if (!(inlier_quantile > 0.0 && inlier_quantile < 1.0)) {
    fail("inlier_quantile must lie in (0, 1)");
  }
  if (!(min_sample_rotation_deg >= 0.0 && min_sample_rotation_deg < 180.0)) {
    fail("min_sample_rotation_deg must lie in [0, 180)");
  }
  if (max_local_iterations < 1) fail("max_local_iterations must be >= 1");
}

NoiseScale EstimatePoseNoise(const std::vector<Rigid3>& poses, const Vec3& tip,
                             const Vec3& post, const NoiseScale* previous,
                             const Eigen::Matrix3d& metric) {
  const int n = static_cast<int>(poses.size());
  const bool isotropic = metric.isIdentity(0.0);
  std::vector<double> norms(n);
  std::vector<Vec3> tool_frame(n);
  for (int k = 0; k < n; ++k) {
    const Vec3 error = poses[k] * tip - post;
    const Vec3 rotated = poses[k].linear().transpose() * error;
    tool_frame[k] = isotropic ? rotated : Vec3(metric * rotated);
    norms[k] = isotropic ? error.norm() : tool_frame[k].norm();
  }
  double radius;
  NoiseScale noise;
  if (previous != nullptr) {
    noise = *previous;
    radius = previous->radius_mm;
  } else {
    std::vector<double> sorted = norms;
    std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
    radius = sorted[n / 2];
    noise.sigma_mm = 0.0;  // EstimateNoiseScale starts at the plain median
  }
  std::vector<double> sorted_norms = norms;
  std::sort(sorted_norms.begin(), sorted_norms.end());
  constexpr int kMaxDofIterations = 10;
  for (int i = 0; i < kMaxDofIterations; ++i) {
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    int inside = 0;
    for (int k = 0; k < n; ++k) {
      if (norms[k] > radius) continue;
      scatter += tool_frame[k] * tool_frame[k].transpose();
      ++inside;
    }
    const double dof = EffectiveDof(scatter, inside);
    const bool settled = i > 0 && std::abs(dof - noise.dof) < 0.01;
    noise = EstimateNoiseScaleSorted(sorted_norms, dof, noise.sigma_mm);
    // A fit to K frames leaves residuals sqrt(1 - 2 / K) of the errors (6
    // parameters over 3K equations).
    if (noise.inliers > 2) {
      const double leverage = std::sqrt(noise.inliers / (noise.inliers - 2.0));
      noise.sigma_mm *= leverage;
      noise.radius_mm *= leverage;
    }
    radius = noise.radius_mm;
    if (settled) break;
  }
  return noise;
}

int SamplesNeeded(double inlier_fraction, double confidence) {
  if (inlier_fraction >= 1.0) return 1;
  const double all_inliers = std::pow(inlier_fraction, 3);
  if (all_inliers <= 0.0) return std::numeric_limits<int>::max();
  const double needed =
      std::ceil(std::log(1.0 - confidence) / std::log1p(-all_inliers));
  return needed >= std::numeric_limits<int>::max()
             ? std::numeric_limits<int>::max()
             : std::max(1, static_cast<int>(needed));
}

ConsensusResult PivotConsensus(const std::vector<Rigid3>& poses,
                               const ConsensusOptions& options) {
  options.Validate();
  if (poses.size() < 3) {
    throw InputError("pivot consensus needs at least 3 frames, got " +
                     std::to_string(poses.size()));
  }
  return Consensus(poses, options).Run();
}

}  // namespace ciscal
