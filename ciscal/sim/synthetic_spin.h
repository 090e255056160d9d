#ifndef CISCAL_SIM_SYNTHETIC_SPIN_H_
#define CISCAL_SIM_SYNTHETIC_SPIN_H_

#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/sim/random.h"

namespace ciscal {

// A spin recording: the tool's tip rests in a divot while
// the hand twists the tool about its shaft. The shaft's direction in the
// tracker frame, d = R_k a for the shaft axis a in the tool frame, stays put
// but for the hand's wobble (a slow tilt of the shaft); the tip stays in
// the divot, so F_k tip = divot for the true poses F_k = (R_k, p_k).
//
// The tracker's pose error: each measured orientation is E_k R_k Exp(w_k),
// with w_k an independent rotation vector of orientation_noise_deg per axis
// in the tool frame and E_k a slowly drifting one (AR(1), as
// sim/synthetic_realistic); positions get independent position_noise_mm.
struct SpinScenario {
  int num_frames = 200;
  Vec3 tip_mm = Vec3(0.0, 0.0, -150.0);  // the tip in the tool frame
  // The shaft axis in the tool frame, from the tip toward the markers (any
  // length; normalised). Real tools' marker origin lies near, not on it.
  Vec3 shaft_axis = Vec3(0.05, -0.03, 1.0);
  // The twist about the shaft sweeps [0, spin_range_deg], back and forth
  // spin_sweeps times (1: one sweep from 0 to the range), at a rate that
  // eases in and out like a hand's.
  double spin_range_deg = 180.0;
  double spin_sweeps = 2.0;
  // The hand's wobble: the shaft tilts by an AR(1) angle per axis (across
  // the shaft) of this standard deviation and correlation time in frames
  // (0: independent between frames).
  double wobble_deg = 0.5;
  double wobble_correlation_frames = 15.0;
  double orientation_noise_deg = 0.1;
  double position_noise_mm = 0.1;
  // The drifting orientation error E_k, per axis (0: none).
  double orientation_error_deg = 0.0;
  double orientation_correlation_frames = 20.0;
  Vec3 divot = Vec3(100.0, -50.0, -1200.0);  // tracker coordinates
};

struct SpinRecording {
  std::vector<Rigid3> poses;            // measured tool-to-tracker poses
  std::vector<Rigid3> true_poses;       // without the tracker's error
  Vec3 tip_mm = Vec3::Zero();           // tool frame
  Vec3 shaft_axis = Vec3::Zero();       // unit, tool frame, tip toward markers
  Vec3 shaft_direction = Vec3::Zero();  // d: unit, tracker frame
  Vec3 divot = Vec3::Zero();
};

// CHECKs num_frames >= 2 and a nonzero shaft_axis.
SpinRecording GenerateSpinRecording(const SpinScenario& scenario, Rng* rng);

}  // namespace ciscal

#endif  // CISCAL_SIM_SYNTHETIC_SPIN_H_
