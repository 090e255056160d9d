#include "ciscal/solvers/registration/registration_input.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <sstream>

#include "ciscal/core/error.h"

namespace ciscal {
namespace {

// Relative size of the second principal extent below which a point set is
// taken as collinear (or all points as one).
constexpr double kCollinearRatio = 1e-6;
// Points closer than this (mm) are one point to any tracker; below it the
// cross-covariance underflows and the rotation is arbitrary.
constexpr double kMinExtentMm = 1e-6;

// Points per block of the rank update: 6 x 128 doubles stay in L1 cache.
constexpr int kBlock = 128;

// Throws unless the centred scatter matrix sum_i x_i x_i^T spans a plane,
// i.e. unless its second eigenvalue is non-negligible. Tested without an
// eigensolver: with eigenvalues l1 >= l2 >= l3, the sum of the principal
// 2x2 minors m is within [l1 l2, 3 l1 l2] and the trace within [l1, 3 l1],
// so m / trace^2 <= ratio^2 matches l2 / l1 <= ratio^2 (extents' ratio
// <= kCollinearRatio) to within a factor of 9.
void CheckSpread(const Eigen::Matrix3d& scatter, const char* which) {
  // A NaN or Inf coordinate makes the sums non-finite: checked here for
  // free instead of in a pass of its own.
  if (!scatter.allFinite()) {
    throw InputError(std::string("registration input: the ") + which +
                     " points hold NaN or Inf; finite coordinates are needed");
  }
  const Eigen::Matrix3d& s = scatter;
  const double trace = s.trace();
  // trace = the sum of the squared principal extents.
  const bool identical = trace <= kMinExtentMm * kMinExtentMm;
  const double minors = s(0, 0) * s(1, 1) - s(0, 1) * s(1, 0) +
                        s(1, 1) * s(2, 2) - s(1, 2) * s(2, 1) +
                        s(0, 0) * s(2, 2) - s(0, 2) * s(2, 0);
  if (!identical &&
      minors > kCollinearRatio * kCollinearRatio * trace * trace) {
    return;
  }
  // The principal extents are the singular values of the centred points,
  // the roots of the scatter's eigenvalues; largest first.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(
      scatter, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d extents =
      solver.eigenvalues().reverse().cwiseMax(0.0).cwiseSqrt();
  std::ostringstream message;
  message << "degenerate registration: the " << which << " points are "
          << (identical ? "all identical" : "collinear")
          << " (principal extents " << extents.transpose()
          << "); 3 or more non-collinear points are needed";
  throw InputError(message.str());
}

void CheckCounts(const PointCloud& from, const PointCloud& to) {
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
}

}  // namespace

RegistrationMoments ComputeRegistrationMoments(const PointCloud& from,
                                               const PointCloud& to) {
  CheckCounts(from, to);
  const int n = from.size();
  const Eigen::Matrix3Xd& a = from.points();
  const Eigen::Matrix3Xd& b = to.points();
  const Vec3 a0 = a.col(0);
  const Vec3 b0 = b.col(0);
  Eigen::Matrix<double, 6, 6> gram = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> sum = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::ColMajor, 6, kBlock> block;
  for (int start = 0; start < n; start += kBlock) {
    const int m = std::min(kBlock, n - start);
    block.resize(6, m);
    block.topRows<3>() = a.middleCols(start, m).colwise() - a0;
    block.bottomRows<3>() = b.middleCols(start, m).colwise() - b0;
    sum += block.rowwise().sum();
    if (m < kBlock) {
      // Small blocks: a coefficient-wise product avoids the setup cost of
      // Eigen's blocked kernels, which win on full blocks.
      gram.triangularView<Eigen::Lower>() +=
          block.lazyProduct(block.transpose());
    } else {
      gram.selfadjointView<Eigen::Lower>().rankUpdate(block);
    }
  }
  // Centre: sum_i (d_i - mean)(d_i - mean)^T = sum_i d_i d_i^T - n mean mean^T.
  const Eigen::Matrix<double, 6, 1> mean = sum / n;
  const Eigen::Matrix<double, 6, 6> centred =
      Eigen::Matrix<double, 6, 6>(gram.selfadjointView<Eigen::Lower>()) -
      n * mean * mean.transpose();
  CheckSpread(centred.topLeftCorner<3, 3>(), "model");
  CheckSpread(centred.bottomRightCorner<3, 3>(), "measured");
  RegistrationMoments moments;
  moments.from_centroid = a0 + mean.head<3>();
  moments.to_centroid = b0 + mean.tail<3>();
  moments.cross_covariance = centred.topRightCorner<3, 3>();
  return moments;
}

void CheckRegistrationInput(const PointCloud& from, const PointCloud& to) {
  ComputeRegistrationMoments(from, to);
}

}  // namespace ciscal
