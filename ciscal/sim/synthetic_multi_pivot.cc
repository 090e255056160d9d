#include "ciscal/sim/synthetic_multi_pivot.h"

#include <glog/logging.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "ciscal/sim/smooth_error_field.h"
#include "ciscal/sim/synthetic.h"

namespace ciscal {
namespace {

constexpr double kPi = 3.14159265358979323846;

double Uniform(double lo, double hi, Rng* rng) {
  return std::uniform_real_distribution<double>(lo, hi)(*rng);
}

int UniformInt(int lo, int hi, Rng* rng) {
  return std::uniform_int_distribution<int>(lo, hi)(*rng);
}

// One draw per statement: see the header.
Vec3 Gaussian3(Rng* rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Vec3 v;
  v.x() = normal(*rng);
  v.y() = normal(*rng);
  v.z() = normal(*rng);
  return v;
}

Vec3 UniformInCube(double half_size, Rng* rng) {
  Vec3 v;
  v.x() = Uniform(-half_size, half_size, rng);
  v.y() = Uniform(-half_size, half_size, rng);
  v.z() = Uniform(-half_size, half_size, rng);
  return v;
}

Eigen::Matrix3d RotationVector(const Vec3& v) {
  const double angle = v.norm();
  if (angle == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

int Frames(double seconds, double rate_hz) {
  return std::max(1, static_cast<int>(std::lround(seconds * rate_hz)));
}

// The true motion, frame by frame, before the poses are formed.
struct Timeline {
  std::vector<Eigen::Quaterniond> orientations;
  std::vector<Vec3> contacts;  // where the tip is
  std::vector<MultiPivotFrameKind> kinds;
  std::vector<int> episodes;

  void Add(const Eigen::Quaterniond& q, const Vec3& contact,
           MultiPivotFrameKind kind, int episode) {
    orientations.push_back(q);
    contacts.push_back(contact);
    kinds.push_back(kind);
    episodes.push_back(episode);
  }
};

// Tip lifted along a half sine and carried from the last frame's contact to
// `to`, the orientation turned to `q` (smooth step, slerp).
void AddTransit(const MultiPivotScenario& s, double rate_hz,
                const Eigen::Quaterniond& q, const Vec3& to, Rng* rng,
                Timeline* t) {
  const Eigen::Quaterniond from_q = t->orientations.back();
  const Vec3 from = t->contacts.back();
  const int n = Frames(Uniform(s.transit_min_s, s.transit_max_s, rng), rate_hz);
  for (int i = 0; i < n; ++i) {
    const double u = (i + 1.0) / (n + 1.0);
    const double step = u * u * (3.0 - 2.0 * u);
    const Vec3 contact = from + step * (to - from) +
                         s.transit_lift_mm * std::sin(kPi * u) * Vec3::UnitZ();
    t->Add(from_q.slerp(step, q), contact, MultiPivotFrameKind::kTransit, -1);
  }
}

// One episode's pivoting on `post`: the orientations (with a still moment
// when drawn) and the contact, with a short slip when drawn.
void AddEpisode(const MultiPivotScenario& s, double rate_hz, const Vec3& post,
                int episode, Rng* rng, Timeline* t) {
  const double amplitude =
      Uniform(s.angle_min_deg, s.angle_max_deg, rng) * kPi / 180.0;
  const int n = Frames(Uniform(s.pivot_min_s, s.pivot_max_s, rng), rate_hz);
  double phase[3];
  for (double& p : phase) p = Uniform(0.0, 2.0 * kPi, rng);
  const Vec3 base_tilt = 0.15 * Gaussian3(rng);
  const Eigen::Quaterniond base(RotationVector(base_tilt));
  const auto orientation = [&](double seconds) {
    const Vec3 angles(
        amplitude * std::sin(2.0 * kPi * 0.8 * seconds + phase[0]),
        amplitude * std::sin(2.0 * kPi * 1.04 * seconds + phase[1]),
        amplitude * std::sin(2.0 * kPi * 0.4 * seconds + phase[2]));
    return base *
           Eigen::Quaterniond(Eigen::AngleAxisd(angles.z(), Vec3::UnitZ()) *
                              Eigen::AngleAxisd(angles.y(), Vec3::UnitY()) *
                              Eigen::AngleAxisd(angles.x(), Vec3::UnitX()));
  };
  // The still moment after pivot frame still_at, the slip inside.
  const bool still = Uniform(0.0, 1.0, rng) < s.still_probability;
  const int still_at = UniformInt(n / 4, std::max(n / 4, 3 * n / 4), rng);
  const int still_frames =
      still ? Frames(Uniform(s.still_min_s, s.still_max_s, rng), rate_hz) : 0;
  const bool slip = Uniform(0.0, 1.0, rng) < s.slip_probability;
  const int slip_frames =
      slip ? Frames(Uniform(s.slip_min_s, s.slip_max_s, rng), rate_hz) : 0;
  const int total = n + still_frames;
  const int slip_at = UniformInt(std::min(2, total - 1),
                                 std::max(2, total - slip_frames - 2), rng);
  const Vec3 slip_direction = Gaussian3(rng).normalized();
  const double slip_height = Uniform(s.slip_min_mm, s.slip_max_mm, rng);
  // The transit before it ends where the pivoting starts.
  if (!t->contacts.empty())
    AddTransit(s, rate_hz, orientation(0.0), post, rng, t);
  int pivot_frame = 0;
  for (int i = 0; i < total; ++i) {
    const bool held = i > still_at && i <= still_at + still_frames;
    if (!held && i > 0) ++pivot_frame;
    MultiPivotFrameKind kind =
        held ? MultiPivotFrameKind::kStill : MultiPivotFrameKind::kPivot;
    Vec3 contact = post;
    if (i >= slip_at && i < slip_at + slip_frames) {
      kind = MultiPivotFrameKind::kSlip;
      contact += slip_direction * slip_height *
                 std::sin(kPi * (i - slip_at + 0.5) / slip_frames);
    }
    t->Add(orientation(pivot_frame / rate_hz), contact, kind, episode);
  }
}

// Slipped runs of 3..8 frames inside the episodes' pivoting frames, away
// from their ends, until `fraction` of those frames is slipped.
void AddSlippedRuns(const MultiPivotScenario& s, Rng* rng, Timeline* t) {
  const int num_frames = static_cast<int>(t->kinds.size());
  int pivoting = 0;
  for (MultiPivotFrameKind kind : t->kinds) {
    pivoting += kind == MultiPivotFrameKind::kPivot;
  }
  const int target =
      static_cast<int>(std::lround(s.slipped_fraction * pivoting));
  int count = 0;
  for (int attempt = 0; count < target && attempt < 10000; ++attempt) {
    const int length = UniformInt(3, 8, rng);
    const int start = UniformInt(0, num_frames - length - 1, rng);
    // The run and a frame either side pivoting in one episode, three frames
    // from its ends.
    bool free = start >= 3 && start + length + 3 < num_frames;
    for (int k = start - 3; free && k < start + length + 3; ++k) {
      free = t->episodes[k] == t->episodes[start] && t->episodes[k] >= 0 &&
             (k < start - 1 || k > start + length ||
              t->kinds[k] == MultiPivotFrameKind::kPivot);
    }
    if (!free) continue;
    const Vec3 direction = Gaussian3(rng).normalized();
    const double height = Uniform(s.slip_min_mm, s.slip_max_mm, rng);
    for (int i = 0; i < length; ++i) {
      t->kinds[start + i] = MultiPivotFrameKind::kSlip;
      t->contacts[start + i] +=
          direction * height * std::sin(kPi * (i + 0.5) / length);
    }
    count += length;
  }
}

}  // namespace

MultiPivotRecording GenerateMultiPivotRecording(const MultiPivotScenario& s,
                                                Rng* rng) {
  CHECK_GE(s.num_posts, 1);
  CHECK_GE(s.num_markers, 3);
  CHECK(s.rate_min_hz > 0.0 && s.rate_min_hz <= s.rate_max_hz);
  CHECK(s.pivot_min_s > 0.0 && s.pivot_min_s <= s.pivot_max_s);
  CHECK(s.transit_min_s > 0.0 && s.transit_min_s <= s.transit_max_s);
  CHECK(s.slipped_fraction >= 0.0 && s.slipped_fraction < 0.5);
  MultiPivotRecording out;
  out.rate_hz = Uniform(s.rate_min_hz, s.rate_max_hz, rng);
  out.tip = Vec3(0.0, 0.0, -s.tip_offset_mm);
  out.geometry = RandomPoints(s.num_markers, s.marker_half_size_mm, rng);
  for (int attempt = 0; static_cast<int>(out.posts.size()) < s.num_posts;
       ++attempt) {
    CHECK_LT(attempt, 100000) << "posts do not fit at this separation";
    const Vec3 post = s.center + UniformInCube(s.post_half_size_mm, rng);
    bool apart = true;
    for (const Vec3& other : out.posts) {
      apart = apart && (post - other).norm() >= s.min_post_separation_mm;
    }
    if (apart) out.posts.push_back(post);
  }

  Timeline t;
  // At rest beside the first post, then onto it.
  const Vec3 rest = out.posts[0] +
                    Vec3(3.0 * s.transit_lift_mm, 0.0, 2.0 * s.transit_lift_mm);
  const int rest_frames = Frames(s.rest_s, out.rate_hz);
  for (int i = 0; i < rest_frames; ++i) {
    t.Add(Eigen::Quaterniond::Identity(), rest, MultiPivotFrameKind::kRest, -1);
  }
  std::vector<int> order;
  for (int p = 0; p < s.num_posts; ++p) order.push_back(p);
  if (s.revisit_first) order.push_back(0);
  for (size_t e = 0; e < order.size(); ++e) {
    AddEpisode(s, out.rate_hz, out.posts[order[e]], static_cast<int>(e), rng,
               &t);
  }
  AddTransit(s, out.rate_hz, Eigen::Quaterniond::Identity(),
             t.contacts.back() +
                 Vec3(3.0 * s.transit_lift_mm, 0.0, 2.0 * s.transit_lift_mm),
             rng, &t);
  for (int i = 0; i < rest_frames; ++i) {
    t.Add(t.orientations.back(), t.contacts.back(), MultiPivotFrameKind::kRest,
          -1);
  }
  if (s.slipped_fraction > 0.0) AddSlippedRuns(s, rng, &t);

  const int num_frames = static_cast<int>(t.kinds.size());
  out.episodes.resize(order.size());
  for (size_t e = 0; e < order.size(); ++e) {
    out.episodes[e].post = order[e];
    out.episodes[e].first_frame = num_frames;
  }
  for (int k = 0; k < num_frames; ++k) {
    if (t.episodes[k] < 0) continue;
    MultiPivotEpisodeTruth& episode = out.episodes[t.episodes[k]];
    episode.first_frame = std::min(episode.first_frame, k);
    episode.last_frame = std::max(episode.last_frame, k);
  }

  const double rho =
      std::exp(-1.0 / (s.orientation_correlation_s * out.rate_hz));
  const double error_sigma = s.orientation_error_deg * kPi / 180.0;
  Vec3 orientation_error = error_sigma * Gaussian3(rng);
  for (int k = 0; k < num_frames; ++k) {
    const Eigen::Matrix3d rotation = t.orientations[k].toRotationMatrix();
    const Rigid3 pose = MakeRigid(rotation, t.contacts[k] - rotation * out.tip);
    out.poses.push_back(pose);
    if (k > 0) {
      const Vec3 innovation = Gaussian3(rng);
      orientation_error = rho * orientation_error +
                          std::sqrt(1.0 - rho * rho) * error_sigma * innovation;
    }
    // The tracker sees the tool turned by the error about its markers'
    // centroid.
    const Vec3 centroid = pose * out.geometry.points().rowwise().mean();
    const Rigid3 seen = Eigen::Translation3d(centroid) *
                        Rigid3(RotationVector(orientation_error)) *
                        Eigen::Translation3d(-centroid) * pose;
    Eigen::Matrix3Xd markers = out.geometry.Transformed(seen).points();
    for (int j = 0; j < markers.cols(); ++j) {
      const Vec3 noise = Gaussian3(rng);
      markers.col(j) += s.noise_sigma_mm * noise;
    }
    out.frames.push_back(PointCloud(markers));
  }
  if (s.field_accuracy_mm > 0.0) {
    const SmoothErrorField field = RandomSmoothErrorField(
        s.field_accuracy_mm, s.field_length_mm, s.field_modes, rng);
    for (PointCloud& frame : out.frames) {
      Eigen::Matrix3Xd markers = frame.points();
      for (int j = 0; j < markers.cols(); ++j) {
        markers.col(j) += field.Displacement(markers.col(j));
      }
      frame = PointCloud(markers);
    }
  }
  out.kinds = std::move(t.kinds);
  out.episode_of_frame = std::move(t.episodes);
  return out;
}

}  // namespace ciscal
