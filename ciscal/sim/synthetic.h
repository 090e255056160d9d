#ifndef CISCAL_SIM_SYNTHETIC_H_
#define CISCAL_SIM_SYNTHETIC_H_

#include <vector>

#include "ciscal/core/pa1_io.h"
#include "ciscal/core/point_cloud.h"
#include "ciscal/sim/distortion.h"
#include "ciscal/sim/random.h"

namespace ciscal {

// Seeded generators of synthetic tracking data with known truth (engine and
// seeding: ciscal/sim/random.h; field distortion: ciscal/sim/distortion.h).

// A uniformly distributed random rotation.
Eigen::Matrix3d RandomRotation(Rng* rng);
// A random rigid transform: uniform rotation, translation in a cube of
// half-size `translation_range_mm`.
Rigid3 RandomRigid(double translation_range_mm, Rng* rng);
// `num_points` points uniform in a cube of half-size `half_size_mm`.
PointCloud RandomPoints(int num_points, double half_size_mm, Rng* rng);
// Adds isotropic Gaussian noise of standard deviation `sigma_mm`.
PointCloud AddNoise(const PointCloud& cloud, double sigma_mm, Rng* rng);

// Measurement errors of the markers beyond isotropic Gaussian noise. All
// default to off; a generator draws nothing from the engine for a model that
// is off, so recordings made without them stay the same.
struct MarkerNoiseModel {
  // Extra Gaussian noise per tracker axis (anisotropic, as EM trackers
  // show), independent of and added to the isotropic sigma.
  Vec3 axis_sigma_mm = Vec3::Zero();
  // The share of single marker measurements (one marker in one frame) that
  // glitch: displaced by a uniform distance in [glitch_min_mm,
  // glitch_max_mm] in a random direction.
  double glitch_fraction = 0.0;
  double glitch_min_mm = 2.0;
  double glitch_max_mm = 10.0;
  // Field distortion strength (0: none) and length scale
  // (RandomFieldDistortion); its centre is the scenario's post.
  double distortion = 0.0;
  double distortion_scale_mm = 200.0;
};

// The per-axis standard deviation of the Gaussian part of the noise:
// sqrt(sigma^2 + axis_sigma^2) on each tracker axis.
Vec3 CombinedSigma(double sigma_mm, const MarkerNoiseModel& model);

// Measures true marker positions: distortion (when given), Gaussian noise of
// the combined per-axis sigma, then glitches, counted into `num_glitches`
// when it is given.
PointCloud MeasureMarkers(const PointCloud& truth, double sigma_mm,
                          const MarkerNoiseModel& model,
                          const PolynomialDistortion* distortion, Rng* rng,
                          int* num_glitches = nullptr);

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
  MarkerNoiseModel noise;  // anisotropic noise, glitches, field distortion
};

struct SyntheticPivot {
  std::vector<PointCloud> frames;   // noisy markers, tracker coordinates
  std::vector<Rigid3> poses;        // true probe-to-tracker transforms
  PointCloud geometry;              // true markers, probe coordinates
  Vec3 tip = Vec3::Zero();          // true tip, probe coordinates
  Vec3 post = Vec3::Zero();         // true post, tracker coordinates
  std::vector<int> outlier_frames;  // indices of slipped frames, ascending
  // Number of glitched marker measurements, and the distortion applied
  // (empty when none).
  int num_glitches = 0;
  PolynomialDistortion distortion;
};

SyntheticPivot GeneratePivotRecording(const PivotScenario& scenario, Rng* rng);

// A point-set registration problem with known truth: model points, the
// true model-to-tracker transform, measured points, and a target (model
// coordinates) at which to measure the target registration error (TRE).
struct RegistrationScenario {
  int num_points = 6;
  double half_size_mm = 50.0;  // model points uniform in this cube
  double translation_range_mm = 200.0;
  double noise_sigma_mm = 0.0;        // isotropic fiducial localisation error
  double target_distance_mm = 150.0;  // target's distance from the centroid
  MarkerNoiseModel noise;
};

struct RegistrationProblem {
  PointCloud model;            // model coordinates
  PointCloud measured;         // tracker coordinates, noisy
  Rigid3 truth;                // model -> tracker
  Vec3 target = Vec3::Zero();  // model coordinates
};

RegistrationProblem GenerateRegistrationProblem(
    const RegistrationScenario& scenario, Rng* rng);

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

// Distorts every EM measurement of `data` (the calreadings' C and the EM
// pivot frames), then adds isotropic EM noise of em_noise_mm; the truth
// (C_expected, posts) stays as it was. Generate `data` without EM noise.
void DistortEmMeasurements(const PolynomialDistortion& distortion,
                           double em_noise_mm, Rng* rng, Pa1Dataset* data);

}  // namespace ciscal

#endif  // CISCAL_SIM_SYNTHETIC_H_
