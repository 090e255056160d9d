#ifndef CISCAL_SOLVERS_MARKER_CONDITIONING_H_
#define CISCAL_SOLVERS_MARKER_CONDITIONING_H_

#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/pivot/probe_poses.h"

namespace ciscal {

// How well a probe's markers fix each frame's rotation, judged against the
// noise measured in the recording itself. A registration of n markers with
// centred geometry g_j under isotropic noise sigma has, to first order, the
// rotation covariance sigma^2 (tr(M) I - M)^-1 with M = sum_j g_j g_j^T
// (Fitzpatrick et al. 1998, IEEE TMI 17(5)); its largest standard deviation
// is sigma / sqrt(l1 + l2), l1 <= l2 the two smallest eigenvalues of M, the
// rotation about the markers' longest axis. Nearly collinear markers make
// l1 + l2 small: 3 markers on an 80 mm line with the middle one 0.1 mm off
// it give sqrt(l1 + l2) = 0.08 mm, so 0.1 mm of noise turns every frame by
// about 70 degrees at random about that axis. The closed form averages those
// poses as if their errors were small and Gaussian and put such a post
// 143 mm off while claiming an 18 mm 95% radius.
struct MarkerConditioning {
  int num_markers = 0;
  // The registrations' noise per coordinate (mm), from their residuals:
  // sum_kj |F_k g_j - G_kj|^2 / (K (3n - 6)). With PA1's geometry (frame 1's
  // noisy markers) that is about sqrt(2) times the marker noise, as both
  // sides of each registration are noisy; it is what turns the poses.
  double noise_sigma_mm = 0.0;
  // sqrt(l1 + l2) (mm): the markers' spread across their longest axis.
  double weakest_spread_mm = 0.0;
  // noise_sigma_mm / weakest_spread_mm, in degrees: the per-frame rotation's
  // standard deviation about its weakest axis.
  double rotation_sigma_deg = 0.0;
};

MarkerConditioning MeasureMarkerConditioning(
    const std::vector<PointCloud>& frames, const ProbePoses& probe);

// Above this per-frame rotation uncertainty, the methods that first fit each
// frame's pose and then the pivot (algebraic, pose) are refused. Their
// second-order bias grows as L s^2 / 2 for a tip L from the markers (s in
// radians): at 3 degrees 0.2 mm for L = 150 mm and it does not average out
// over frames, while the joint marker model, which uses the pivot constraint
// to fix each rotation, is unaffected. A usual probe (markers 40 mm apart,
// 0.5 mm noise) is at 0.4 degrees.
constexpr double kMaxPoseRotationSigmaDeg = 3.0;

// Throws InputError, saying what was measured and that the joint marker
// model (--model=markers) can use such a recording, when
// rotation_sigma_deg exceeds kMaxPoseRotationSigmaDeg.
void CheckPoseMethodConditioning(const MarkerConditioning& conditioning);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_MARKER_CONDITIONING_H_
