#ifndef CISCAL_CORE_SYNTHETIC_PA2_H_
#define CISCAL_CORE_SYNTHETIC_PA2_H_

#include <string>
#include <vector>

#include "ciscal/core/pa2_io.h"
#include "ciscal/sim/synthetic.h"

namespace ciscal {

// A complete PA2 data set with known truth: a PA1 set whose EM probe (its
// geometry and tip known) also touches fiducials, whose CT coordinates are
// those in EM mapped by a random EM -> CT transform, and navigates to random
// targets near them. The probe tilts within +-pivot_angle_deg when touching.
struct Pa2Scenario {
  Pa1Scenario pa1;
  int num_fiducials = 6;
  int num_nav_frames = 4;
  double fiducial_half_size_mm = 80.0;  // fiducials uniform in this cube
};

struct Pa2Dataset {
  Pa1Dataset pa1;
  PointCloud ct_fiducials;
  std::vector<PointCloud> em_fiducials;
  std::vector<PointCloud> em_nav;
  PointCloud output2;     // the true tips in CT
  Auxiliary2 auxiliary2;  // the true tips in EM and CT
  Rigid3 ct_to_em = Rigid3::Identity();
};

Pa2Dataset GeneratePa2Dataset(const Pa2Scenario& scenario, Rng* rng);

// Distorts every EM measurement of `data` (calibration C, pivot, fiducial and
// navigation frames), then adds isotropic EM noise of em_noise_mm, as
// DistortEmMeasurements does for PA1; the truth stays. Generate `data`
// without EM noise.
void DistortPa2EmMeasurements(const PolynomialDistortion& distortion,
                              double em_noise_mm, Rng* rng, Pa2Dataset* data);

// Writes every file of the set as <root>-<kind>.txt (inputs and truth).
void WritePa2Dataset(const std::string& root, const Pa2Dataset& data);

}  // namespace ciscal

#endif  // CISCAL_CORE_SYNTHETIC_PA2_H_
