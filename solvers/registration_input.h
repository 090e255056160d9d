#ifndef CISCAL_SOLVERS_REGISTRATION_INPUT_H_
#define CISCAL_SOLVERS_REGISTRATION_INPUT_H_

#include "core/point_cloud.h"

namespace ciscal {

// Throws InputError unless `from` and `to` hold the same number of points,
// at least 3, and neither set is collinear: what every point-set
// registration needs for a unique rotation.
void CheckRegistrationInput(const PointCloud& from, const PointCloud& to);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_REGISTRATION_INPUT_H_
