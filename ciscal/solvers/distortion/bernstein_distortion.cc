#include "ciscal/solvers/distortion/bernstein_distortion.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>

namespace ciscal {
namespace {

// B_i^n(u) for i = 0..n; also valid outside [0,1] (extrapolation).
Eigen::VectorXd Bernstein1d(int degree, double u) {
  Eigen::VectorXd values(degree + 1);
  double binomial = 1.0;
  for (int i = 0; i <= degree; ++i) {
    double term = binomial;
    for (int p = 0; p < i; ++p) term *= u;
    for (int p = 0; p < degree - i; ++p) term *= 1.0 - u;
    values[i] = term;
    binomial = binomial * (degree - i) / (i + 1);
  }
  return values;
}

}  // namespace

Box3 BoundingBox(const std::vector<PointCloud>& frames) {
  CHECK(!frames.empty() && !frames[0].empty());
  Box3 box{frames[0].point(0), frames[0].point(0)};
  for (const PointCloud& frame : frames) {
    if (frame.empty()) continue;
    box.min = box.min.cwiseMin(frame.points().rowwise().minCoeff());
    box.max = box.max.cwiseMax(frame.points().rowwise().maxCoeff());
  }
  return box;
}

double DistanceOutside(const Box3& box, const Vec3& p) {
  return (box.min - p).cwiseMax(p - box.max).cwiseMax(0.0).norm();
}

Eigen::MatrixXd BernsteinDesignMatrix(const Box3& box, int degree,
                                      const Eigen::Matrix3Xd& points) {
  CHECK_GE(degree, 0);
  const Vec3 extent = box.max - box.min;
  CHECK((extent.array() > 0.0).all()) << "flat distortion box";
  const int m = degree + 1;
  Eigen::MatrixXd design(points.cols(), m * m * m);
  for (int p = 0; p < points.cols(); ++p) {
    const Vec3 u = (points.col(p) - box.min).cwiseQuotient(extent);
    const Eigen::VectorXd bx = Bernstein1d(degree, u.x());
    const Eigen::VectorXd by = Bernstein1d(degree, u.y());
    const Eigen::VectorXd bz = Bernstein1d(degree, u.z());
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < m; ++j) {
        for (int k = 0; k < m; ++k) {
          design(p, (i * m + j) * m + k) = bx[i] * by[j] * bz[k];
        }
      }
    }
  }
  return design;
}

const char* DistortionDirectionName(DistortionDirection direction) {
  return direction == DistortionDirection::kField ? "field" : "correction";
}

Eigen::Matrix3Xd BernsteinDistortion::Displacement(
    const Eigen::Matrix3Xd& points) const {
  return (BernsteinDesignMatrix(box, degree, points) * coefficients)
      .transpose();
}

Eigen::Matrix3Xd BernsteinDistortion::Correct(
    const Eigen::Matrix3Xd& measured) const {
  if (coefficients.size() == 0) return measured;
  if (direction == DistortionDirection::kCorrection) {
    return measured + Displacement(measured);
  }
  // x <- measured - d(x): the error shrinks by |grad d| per step, so a few
  // percent of distortion reaches 1e-9 mm in a handful of steps.
  constexpr int kMaxIterations = 100;
  constexpr double kToleranceMm = 1e-9;
  Eigen::Matrix3Xd x = measured;
  for (int i = 0; i < kMaxIterations; ++i) {
    const Eigen::Matrix3Xd next = measured - Displacement(x);
    const double change = (next - x).cwiseAbs().maxCoeff();
    x = next;
    if (change < kToleranceMm) return x;
  }
  // Not converged: |grad d| >= 1 somewhere, the field folds space and has
  // no inverse there. The last iterate is returned; such a model corrects
  // held-out frames badly, so cross-validation does not choose it.
  return x;
}

DistortionNormalEquations& DistortionNormalEquations::operator+=(
    const DistortionNormalEquations& o) {
  if (num_points == 0) return *this = o;
  gram += o.gram;
  rhs += o.rhs;
  num_points += o.num_points;
  return *this;
}

DistortionNormalEquations& DistortionNormalEquations::operator-=(
    const DistortionNormalEquations& o) {
  gram -= o.gram;
  rhs -= o.rhs;
  num_points -= o.num_points;
  return *this;
}

DistortionNormalEquations BernsteinNormalEquations(
    const Box3& box, int degree, const Eigen::Matrix3Xd& measured,
    const Eigen::Matrix3Xd& expected) {
  CHECK_EQ(measured.cols(), expected.cols());
  const Eigen::MatrixXd design = BernsteinDesignMatrix(box, degree, measured);
  return {design.transpose() * design,
          design.transpose() * (expected - measured).transpose(),
          static_cast<int>(measured.cols())};
}

std::vector<Eigen::MatrixX3d> SolveBernsteinDistortion(
    const DistortionNormalEquations& equations,
    const std::vector<double>& ridges) {
  CHECK_GT(equations.num_points, 0);
  // Reused across ridges: large allocations are slow to fault in.
  Eigen::MatrixXd system(equations.gram.rows(), equations.gram.cols());
  Eigen::LLT<Eigen::MatrixXd> llt(equations.gram.rows());
  std::vector<Eigen::MatrixX3d> solutions;
  solutions.reserve(ridges.size());
  for (double ridge : ridges) {
    CHECK_GT(ridge, 0.0);
    system = equations.gram;
    system.diagonal().array() += ridge * equations.num_points;
    solutions.push_back(llt.compute(system).solve(equations.rhs));
  }
  return solutions;
}

}  // namespace ciscal
