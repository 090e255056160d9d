#include "ciscal/solvers/digitization/pivot_episodes.h"

#include <algorithm>
#include <cmath>

#include "ciscal/core/error.h"
#include "ciscal/core/string_util.h"
#include "ciscal/solvers/optim/loss_scale.h"
#include "ciscal/solvers/pivot/pivot_normal_equations.h"

namespace ciscal {
namespace {

// The largest distance of the tool origin from its first position.
double ShaftMotion(const std::vector<Rigid3>& poses,
                   const std::vector<int>& frames) {
  double motion = 0.0;
  for (int k : frames) {
    motion = std::max(
        motion,
        (poses[k].translation() - poses[frames.front()].translation()).norm());
  }
  return motion;
}

}  // namespace

void PivotEpisodeOptions::Validate() const {
  const auto positive = [](double value, const char* name) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      throw InputError(std::string("pivot episodes: ") + name +
                       " must be a positive number");
    }
  };
  positive(frame_rate_hz, "frame_rate_hz");
  positive(window_s, "window_s");
  positive(gate_mm, "gate_mm");
  positive(max_interruption_s, "max_interruption_s");
  if (!(min_shaft_motion_mm >= 0.0) || !std::isfinite(min_shaft_motion_mm)) {
    throw InputError("pivot episodes: min_shaft_motion_mm must be >= 0");
  }
  if (!(gate_quantile > 0.0 && gate_quantile < 1.0)) {
    throw InputError("pivot episodes: gate_quantile must lie in (0, 1)");
  }
}

int PivotEpisodeOptions::WindowFrames() const {
  return std::max(5, static_cast<int>(std::lround(window_s * frame_rate_hz)));
}

int PivotEpisodeOptions::InterruptionFrames() const {
  return std::max(
      1, static_cast<int>(std::lround(max_interruption_s * frame_rate_hz)));
}

const char* PivotFrameUseName(PivotFrameUse use) {
  switch (use) {
    case PivotFrameUse::kEpisode:
      return "episode";
    case PivotFrameUse::kSlip:
      return "slip";
    case PivotFrameUse::kTransit:
      return "transit";
    case PivotFrameUse::kStill:
      return "still";
  }
  return "?";
}

NoiseScale EstimateTipNoise(const std::vector<Vec3>& residuals_mm) {
  std::vector<double> norms;
  for (const Vec3& r : residuals_mm) norms.push_back(r.norm());
  // The shape from the residuals inside the first estimate's 99.9% radius:
  // slips would make it theirs.
  NoiseScale noise = EstimateNoiseScale(norms, 3.0);
  for (int pass = 0; pass < 2; ++pass) {
    const double radius = noise.Radius(0.999);
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    int inside = 0;
    for (const Vec3& r : residuals_mm) {
      if (r.norm() > radius) continue;
      scatter += r * r.transpose();
      ++inside;
    }
    noise = EstimateNoiseScale(norms, EffectiveDof(scatter, inside),
                               noise.sigma_mm);
  }
  return noise;
}

PivotSegmentation SegmentPivotEpisodes(const std::vector<Rigid3>& poses,
                                       const Vec3& tip, const NoiseScale* noise,
                                       const PivotEpisodeOptions& options) {
  options.Validate();
  const int num_frames = static_cast<int>(poses.size());
  PivotSegmentation result;
  result.gate_mm =
      std::max(options.gate_mm,
               noise == nullptr ? 0.0 : noise->Radius(options.gate_quantile));
  const double gate = result.gate_mm;
  std::vector<Vec3> x(num_frames);
  for (int k = 0; k < num_frames; ++k) x[k] = poses[k] * tip;
  result.use.assign(num_frames, PivotFrameUse::kTransit);
  const int window = options.WindowFrames();
  const int max_gap = options.InterruptionFrames();
  int start = 0;
  while (start < num_frames) {
    PivotEpisode run;
    run.frames.push_back(start);
    Vec3 sum = x[start];
    for (int j = start + 1; j < num_frames; ++j) {
      const Vec3 anchor = sum / run.frames.size();
      if ((x[j] - anchor).norm() <= gate) {
        run.frames.push_back(j);
        sum += x[j];
      } else if (j - run.frames.back() > max_gap) {
        break;
      }
    }
    run.first_frame = start;
    run.last_frame = run.frames.back();
    run.shaft_motion_mm = ShaftMotion(poses, run.frames);
    const bool long_enough = run.last_frame - run.first_frame + 1 >= window &&
                             2 * static_cast<int>(run.frames.size()) >= window;
    if (long_enough && run.shaft_motion_mm >= options.min_shaft_motion_mm) {
      run.point = sum / run.frames.size();
      size_t next = 0;
      for (int k = run.first_frame; k <= run.last_frame; ++k) {
        if (next < run.frames.size() && run.frames[next] == k) {
          result.use[k] = PivotFrameUse::kEpisode;
          ++next;
        } else {
          result.use[k] = PivotFrameUse::kSlip;
          run.slip_frames.push_back(k);
        }
      }
      start = run.last_frame + 1;
      result.episodes.push_back(std::move(run));
    } else {
      ++start;
    }
  }
  // Outside the episodes: still when neither the tip nor the origin moved
  // by the gate since the frame before (or, for the first, after).
  for (int k = 0; k < num_frames; ++k) {
    if (result.use[k] != PivotFrameUse::kTransit || num_frames < 2) continue;
    const int other = k > 0 ? k - 1 : 1;
    const bool still =
        (x[k] - x[other]).norm() <= gate &&
        (poses[k].translation() - poses[other].translation()).norm() <= gate;
    if (still) result.use[k] = PivotFrameUse::kStill;
  }
  return result;
}

PivotTipSeed SeedPivotTip(const std::vector<Rigid3>& poses,
                          const PivotEpisodeOptions& options) {
  options.Validate();
  const int num_frames = static_cast<int>(poses.size());
  const int window = options.WindowFrames();
  const int step = std::max(1, window / 2);
  struct Fit {
    int first;
    Vec3 tip;
    double rms;
  };
  std::vector<Fit> fits;
  for (int first = 0; first + window <= num_frames; first += step) {
    std::vector<int> frames(window);
    for (int i = 0; i < window; ++i) frames[i] = first + i;
    if (ShaftMotion(poses, frames) < options.min_shaft_motion_mm) continue;
    PivotNormalEquations equations;
    for (int k : frames) equations.Add(poses[k]);
    Vec3 tip, post;
    // Barely turning windows do not determine the tip.
    if (!equations.Solve(&tip, &post, 1e-4)) continue;
    double sum = 0.0;
    for (int k : frames) sum += (poses[k] * tip - post).squaredNorm();
    fits.push_back({first, tip, std::sqrt(sum / window)});
  }
  if (fits.empty()) {
    throw InputError("no pivot found: no window of " + std::to_string(window) +
                     " frames in which the tool origin moved " +
                     std::to_string(options.min_shaft_motion_mm) +
                     " mm while it turned (check --frame_rate_hz)");
  }
  double best = fits[0].rms;
  for (const Fit& fit : fits) best = std::min(best, fit.rms);
  std::vector<double> coordinates[3];
  std::vector<Vec3> residuals;
  PivotTipSeed seed;
  for (const Fit& fit : fits) {
    if (fit.rms > 3.0 * best) continue;
    ++seed.windows;
    for (int a = 0; a < 3; ++a) coordinates[a].push_back(fit.tip(a));
  }
  for (int a = 0; a < 3; ++a) {
    std::vector<double>& c = coordinates[a];
    std::nth_element(c.begin(), c.begin() + c.size() / 2, c.end());
    seed.tip(a) = c[c.size() / 2];
  }
  // The noise of the pivoting windows' residuals at the seed tip.
  for (const Fit& fit : fits) {
    if (fit.rms > 3.0 * best) continue;
    Vec3 mean = Vec3::Zero();
    for (int i = 0; i < window; ++i) mean += poses[fit.first + i] * seed.tip;
    mean /= window;
    for (int i = 0; i < window; ++i) {
      residuals.push_back(poses[fit.first + i] * seed.tip - mean);
    }
  }
  seed.noise = EstimateTipNoise(residuals);
  return seed;
}

}  // namespace ciscal
