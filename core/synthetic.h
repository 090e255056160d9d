#ifndef CISCAL_CORE_SYNTHETIC_H_
#define CISCAL_CORE_SYNTHETIC_H_

#include <cstdint>
#include <random>
#include <vector>

#include "core/pa1_io.h"
#include "core/point_cloud.h"

namespace ciscal {

// Seeded generators of synthetic tracking data with known truth. Every
// generator takes the random engine explicitly, so callers fix and print the
// seed.
using Rng = std::mt19937_64;

// A uniformly distributed random rotation.
Eigen::Matrix3d RandomRotation(Rng* rng);
// A random rigid transform: uniform rotation, translation in a cube of
// half-size `translation_range_mm`.
Rigid3 RandomRigid(double translation_range_mm, Rng* rng);
// `num_points` points uniform in a cube of half-size `half_size_mm`.
PointCloud RandomPoints(int num_points, double half_size_mm, Rng* rng);
// Adds isotropic Gaussian noise of standard deviation `sigma_mm`.
PointCloud AddNoise(const PointCloud& cloud, double sigma_mm, Rng* rng);

// A pivoting tool: markers on a rigid body, tip at a fixed offset, pivoted
// about a post.
struct PivotScenario {
  int num_markers = 6;
  int num_frames = 12;
  double marker_half_size_mm = 40.0;  // markers uniform in this cube
  double tip_offset_mm = 150.0;       // tip distance below the markers
  double pivot_angle_deg = 30.0;      // tilt and spin uniform in +-this
  Vec3 post = Vec3(200.0, 200.0, 200.0);
  double noise_sigma_mm = 0.0;  // isotropic marker noise
  // Frames in which the tip slipped off the post by a uniform distance in
  // [slip_min_mm, slip_max_mm] in a random direction.
  double outlier_fraction = 0.0;
  double slip_min_mm = 5.0;
  double slip_max_mm = 20.0;
};

struct PivotRecording {
  std::vector<PointCloud> frames;   // noisy markers, tracker coordinates
  std::vector<Rigid3> poses;        // true probe-to-tracker transforms
  PointCloud geometry;              // true markers, probe coordinates
  Vec3 tip = Vec3::Zero();          // true tip, probe coordinates
  Vec3 post = Vec3::Zero();         // true post, tracker coordinates
  std::vector<int> outlier_frames;  // indices of slipped frames, ascending
};

PivotRecording GeneratePivotRecording(const PivotScenario& scenario, Rng* rng);

// A complete PA1 data set with the course's geometry (calibration body,
// EM base 1.5 m from the optical tracker) and known truth.
struct Pa1Scenario {
  int num_cal_frames = 8;
  int num_pivot_frames = 12;
  double em_noise_mm = 0.0;
  double optical_noise_mm = 0.0;
  double pivot_angle_deg = 30.0;
};

struct Pa1Dataset {
  CalBody calbody;
  std::vector<CalFrame> calreadings;
  EmPivot empivot;
  std::vector<OptFrame> optpivot;
  Output1 truth;  // true posts and true C_expected (noise-free)
  Auxiliary auxiliary;
};

Pa1Dataset GeneratePa1Dataset(const Pa1Scenario& scenario, Rng* rng);

}  // namespace ciscal

#endif  // CISCAL_CORE_SYNTHETIC_H_
