#include "ciscal/sim/synthetic_realistic.h"

#include <glog/logging.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "ciscal/sim/random.h"

namespace ciscal {
namespace {

constexpr double kPi = 3.14159265358979323846;

double Uniform(double lo, double hi, Rng* rng) {
  return std::uniform_real_distribution<double>(lo, hi)(*rng);
}

Vec3 Gaussian3(Rng* rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  return DrawZyx([&] { return normal(*rng); });
}

Eigen::Matrix3d RotationVector(const Vec3& v) {
  const double angle = v.norm();
  if (angle == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

// Slipped segments: non-overlapping runs inside [first, end), together
// about `fraction` of that range. Returns the frames, ascending, and each
// run's frames' bump heights as offsets through *offsets.
void DrawSegments(const RealisticPivotScenario& s, int first, int end, Rng* rng,
                  std::vector<Vec3>* offsets, std::vector<int>* slipped) {
  const int range = end - first;
  const int target = static_cast<int>(std::lround(s.slipped_fraction * range));
  std::vector<char> taken(range, 0);
  int count = 0;
  for (int attempt = 0; count < target && attempt < 1000; ++attempt) {
    int length = std::uniform_int_distribution<int>(s.segment_min_frames,
                                                    s.segment_max_frames)(*rng);
    length = std::min(length, std::max(s.segment_min_frames, target - count));
    if (length > range) break;
    const int start =
        std::uniform_int_distribution<int>(0, range - length)(*rng);
    // Keep a free frame on either side so that runs stay separate.
    bool free = true;
    for (int i = std::max(0, start - 1);
         i < std::min(range, start + length + 1); ++i) {
      free = free && !taken[i];
    }
    if (!free) continue;
    const Vec3 direction = Gaussian3(rng).normalized();
    const double height = Uniform(s.slip_min_mm, s.slip_max_mm, rng);
    for (int i = 0; i < length; ++i) {
      taken[start + i] = 1;
      (*offsets)[first + start + i] =
          direction * height * std::sin(kPi * (i + 0.5) / length);
    }
    count += length;
  }
  for (int i = 0; i < range; ++i) {
    if (taken[i]) slipped->push_back(first + i);
  }
}

}  // namespace

RealisticPivotRecording GenerateRealisticPivotRecording(
    const RealisticPivotScenario& s, Rng* rng) {
  CHECK_GE(s.num_markers, 3);
  CHECK_GE(s.num_frames, 2);
  CHECK_LE(s.transit_frames, s.num_frames);
  CHECK_LE(s.segment_min_frames, s.segment_max_frames);
  RealisticPivotRecording out;
  SyntheticPivot& rec = out.recording;
  rec.post = s.post;
  rec.tip = Vec3(0.0, 0.0, -s.tip_offset_mm);
  rec.geometry = s.geometry.size() > 0
                     ? s.geometry
                     : RandomPoints(s.num_markers, s.marker_half_size_mm, rng);
  if (s.field_accuracy_mm > 0.0) {
    out.field = RandomSmoothErrorField(s.field_accuracy_mm, s.field_length_mm,
                                       s.field_modes, rng);
  }
  const int total = s.num_frames + s.static_tail_frames;
  const double amplitude = s.pivot_angle_deg * kPi / 180.0;
  double phase[3];
  for (double& p : phase) p = Uniform(0.0, 2.0 * kPi, rng);

  std::vector<Vec3> offsets(total, Vec3::Zero());
  const Vec3 transit_direction = Gaussian3(rng).normalized();
  for (int k = 0; k < s.transit_frames; ++k) {
    offsets[k] = transit_direction * s.transit_distance_mm *
                 (1.0 - static_cast<double>(k + 1) / (s.transit_frames + 1));
    out.transit_frames.push_back(k);
  }
  DrawSegments(s, s.transit_frames, s.num_frames, rng, &offsets,
               &out.slipped_frames);
  std::merge(out.transit_frames.begin(), out.transit_frames.end(),
             out.slipped_frames.begin(), out.slipped_frames.end(),
             std::back_inserter(rec.outlier_frames));

  const double rho = std::exp(-1.0 / s.orientation_correlation_frames);
  const double error_sigma = s.orientation_error_deg * kPi / 180.0;
  Vec3 orientation_error = error_sigma * Gaussian3(rng);
  for (int k = 0; k < total; ++k) {
    const int moving = std::min(k, s.num_frames - 1);
    if (k >= s.num_frames) out.static_frames.push_back(k);
    const double u = static_cast<double>(moving) / (s.num_frames - 1);
    const Vec3 angles(
        amplitude * std::sin(2.0 * kPi * s.sweeps * u + phase[0]),
        amplitude * std::sin(2.0 * kPi * 1.3 * s.sweeps * u + phase[1]),
        amplitude * std::sin(2.0 * kPi * 0.5 * u + phase[2]));
    const Eigen::Matrix3d rotation =
        (Eigen::AngleAxisd(angles.z(), Vec3::UnitZ()) *
         Eigen::AngleAxisd(angles.y(), Vec3::UnitY()) *
         Eigen::AngleAxisd(angles.x(), Vec3::UnitX()))
            .toRotationMatrix();
    const Vec3 contact = s.post + offsets[moving];
    const Rigid3 pose = MakeRigid(rotation, contact - rotation * rec.tip);
    rec.poses.push_back(pose);

    if (k > 0) {
      orientation_error = rho * orientation_error + std::sqrt(1.0 - rho * rho) *
                                                        error_sigma *
                                                        Gaussian3(rng);
    }
    Eigen::Matrix3Xd markers = rec.geometry.Transformed(pose).points();
    const Vec3 centroid = markers.rowwise().mean();
    markers =
        (RotationVector(orientation_error) * (markers.colwise() - centroid))
            .colwise() +
        centroid;
    for (int j = 0; j < markers.cols(); ++j) {
      if (s.field_accuracy_mm > 0.0) {
        markers.col(j) += out.field.Displacement(markers.col(j));
      }
      markers.col(j) += s.noise_sigma_mm * Gaussian3(rng);
    }
    rec.frames.push_back(PointCloud(markers));
  }
  return out;
}

}  // namespace ciscal
