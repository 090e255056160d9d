#ifndef CISCAL_SOLVERS_PIVOT_JOINT_H_
#define CISCAL_SOLVERS_PIVOT_JOINT_H_

#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/optim/refine_options.h"
#include "ciscal/solvers/pivot/pivot_types.h"
#include "ciscal/solvers/pivot/probe_poses.h"

namespace ciscal {

// Marker-level joint maximum-likelihood pivot calibration. Every marker j of
// every frame k is observed as
//   G_kj = R_k (g_j - tip) + post + noise,
// i.e. the frame's translation is fixed by the pivot constraint
// F_k tip = post; the frames' rotations R_k, the probe geometry g_j, the tip
// and the post are estimated together. Under isotropic Gaussian marker noise
// this is the maximum-likelihood estimate (the two-step methods first fit
// each pose, then the pivot, and do not use the constraint while fitting).
//
// Gauge: the residual only depends on h_j = g_j - tip and on R_k, and is
// unchanged by (R_k, h_j) -> (R_k Q^T, Q h_j) for any rotation Q. The problem
// is solved in (R_k, h_j, post), which removes the translation freedom, and
// the rotation freedom is fixed by holding R_0 = I constant (the probe's axes
// are the tracker's axes in the first frame, as in PA1). The probe origin is
// then put at the markers' centroid, again as in PA1: tip = -mean_j h_j and
// g_j = h_j + tip. The post does not depend on the gauge. So J^T J is
// regular and its inverse needs no pseudo-inverse.
//
// The robust loss acts per frame on the frame's mean squared marker residual
// (built with scale c sqrt(n_markers), see ScaledLossOptions), so
// `options.loss.scale_mm` is the RMS marker distance at which a frame starts
// to be down-weighted. sigma^2, when estimated, is the sum of squared
// residuals of the frames not rejected over 3 n K' - 3 K' - 3 n.
//
// The covariances of tip and post are the marginal covariance of h_j and
// post at the solution (robust weights included; the rotations of rejected
// frames, which carry no information, are held fixed), scaled by sigma^2,
// computed by the Schur complement of the per-frame rotations
// (SchurMarginalCovariance: linear in frames; it equals ceres::Covariance's
// dense SVD, which took 2.2 GB and 180 s at 1000 frames).
//
// Starts from `initial_poses` (EstimateProbePoses) and `initial` (the
// algebraic pivot on those poses). Throws InputError on bad loss options,
// frames with differing marker counts, or a loss that rejected all but two
// frames or more (CheckKept).
PivotEstimate RefinePivotJoint(const std::vector<PointCloud>& frames,
                               const ProbePoses& initial_poses,
                               const PivotResult& initial,
                               const RefineOptions& options = {});

// The same model with a post per frame (landmark digitizing,
// ciscal/solvers/digitization/multi_pivot_markers.h):
//   G_kj = R_k (g_j - tip) + q_e(k) + noise,   e(k) = post_of_frame[k],
// in the same gauge, from `initial_poses` and the start's tip (in their
// tool frame) and posts, with options.loss on each frame as above. Every
// frame is used; the geometry, tip and poses come back in the probe frame
// of the gauge (first frame's axes, markers' centroid). No covariance.
struct JointPostsFit {
  PointCloud geometry;
  Vec3 tip = Vec3::Zero();
  std::vector<Vec3> posts;
  std::vector<Rigid3> poses;
  std::vector<double> squared_norms;  // sum_j |e_kj|^2 per frame
  SolverStats solver;
};
JointPostsFit RefineJointPosts(const std::vector<PointCloud>& frames,
                               const std::vector<int>& post_of_frame,
                               const ProbePoses& initial_poses, const Vec3& tip,
                               const std::vector<Vec3>& posts,
                               const RefineOptions& options);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_PIVOT_JOINT_H_
