#include "solvers/registration_input.h"

#include <Eigen/SVD>
#include <sstream>

#include "core/error.h"

namespace ciscal {
namespace {

// Relative size of the second principal extent below which a point set is
// taken as collinear (or all points as one).
constexpr double kCollinearRatio = 1e-6;
// Points closer than this (mm) are one point to any tracker; below it the
// cross-covariance underflows and the rotation is arbitrary.
constexpr double kMinExtentMm = 1e-6;

void CheckSpread(const PointCloud& cloud, const char* which) {
  if (!cloud.points().allFinite()) {
    throw InputError(std::string("registration input: the ") + which +
                     " points hold NaN or Inf; finite coordinates are needed");
  }
  const Eigen::Vector3d extents =
      cloud.Centered().points().jacobiSvd().singularValues();
  const bool identical = extents[0] <= kMinExtentMm;
  if (identical || extents[1] <= kCollinearRatio * extents[0]) {
    std::ostringstream message;
    message << "degenerate registration: the " << which << " points are "
            << (identical ? "all identical" : "collinear")
            << " (principal extents " << extents.transpose()
            << "); 3 or more non-collinear points are needed";
    throw InputError(message.str());
  }
}

}  // namespace

void CheckRegistrationInput(const PointCloud& from, const PointCloud& to) {
  if (from.size() != to.size()) {
    throw InputError("registration of mismatched point sets: " +
                     std::to_string(from.size()) + " model points but " +
                     std::to_string(to.size()) +
                     " measured points; they must correspond one to one");
  }
  if (from.size() < 3) {
    throw InputError("registration needs at least 3 points, got " +
                     std::to_string(from.size()));
  }
  CheckSpread(from, "model");
  CheckSpread(to, "measured");
}

}  // namespace ciscal
