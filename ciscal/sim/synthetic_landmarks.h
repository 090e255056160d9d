#ifndef CISCAL_SIM_SYNTHETIC_LANDMARKS_H_
#define CISCAL_SIM_SYNTHETIC_LANDMARKS_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/sim/random.h"

namespace ciscal {

// A landmark registration with known truth: landmarks on a model (the fixed
// frame, e.g. an image), digitized in a tracker frame (moving). The model's
// localisation error is anisotropic (an image's slice direction z is
// coarser), the digitization's isotropic; `covariances` is their sum in
// fixed coordinates, the FLE of each pair.
struct LandmarkScenario {
  int num_landmarks = 8;
  // Landmarks on the upper half of an ellipsoid with these semi-axes (a
  // head-sized phantom), centred at the origin of the model.
  Vec3 semi_axes_mm = Vec3(80.0, 100.0, 60.0);
  Vec3 model_sigma_mm = Vec3(0.3, 0.3, 1.0);  // per model axis
  double digitizer_sigma_mm = 0.25;           // per tracker axis
  double translation_range_mm = 300.0;        // of the tracker pose
  // Digitization slips: landmark `slip_landmark` (-1: none) is touched
  // `slip_mm` off, in a random direction.
  int slip_landmark = -1;
  double slip_mm = 0.0;
  int num_targets = 2;  // inside the ellipsoid, at half its semi-axes
};

struct LandmarkProblem {
  std::vector<std::string> labels;  // "F-1", ...
  PointCloud model_true;            // fixed frame, exact
  PointCloud fixed;                 // the model's localised landmarks
  PointCloud moving;                // digitized, tracker frame
  Rigid3 moving_to_fixed = Rigid3::Identity();  // the truth
  std::vector<Eigen::Matrix3d> covariances;     // per pair, fixed frame
  std::vector<std::string> target_labels;       // "T-1", ...
  PointCloud targets;                           // fixed frame
};

// Noise-free landmarks and targets (deterministic given the rng state),
// then Gaussian errors with the scenario's sigmas. `DrawLandmarkNoise`
// redraws only the errors of `problem` (for Monte Carlo trials).
LandmarkProblem GenerateLandmarkProblem(const LandmarkScenario& scenario,
                                        Rng* rng);
void DrawLandmarkNoise(const LandmarkScenario& scenario,
                       LandmarkProblem* problem, Rng* rng);

}  // namespace ciscal

#endif  // CISCAL_SIM_SYNTHETIC_LANDMARKS_H_
