#ifndef CISCAL_SOLVERS_REGISTRATION_INPUT_H_
#define CISCAL_SOLVERS_REGISTRATION_INPUT_H_

#include "ciscal/core/point_cloud.h"

namespace ciscal {

// What closed-form rigid registration needs of two corresponding point sets.
struct RegistrationMoments {
  Vec3 from_centroid = Vec3::Zero();
  Vec3 to_centroid = Vec3::Zero();
  // sum_i (a_i - mean a)(b_i - mean b)^T over the corresponding points.
  Eigen::Matrix3d cross_covariance = Eigen::Matrix3d::Zero();
};

// Checks the input as CheckRegistrationInput does and returns the moments,
// from a single pass over both sets: points are shifted by the first one
// (which keeps the sums free of cancellation for data far from the origin)
// and accumulated in cache-sized blocks as one 6x6 symmetric rank update,
// whose blocks are both scatter matrices (for the collinearity check) and
// the cross-covariance.
RegistrationMoments ComputeRegistrationMoments(const PointCloud& from,
                                               const PointCloud& to);

// Throws InputError unless `from` and `to` hold the same number of points,
// at least 3, and neither set is collinear: what every point-set
// registration needs for a unique rotation.
void CheckRegistrationInput(const PointCloud& from, const PointCloud& to);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_REGISTRATION_INPUT_H_
