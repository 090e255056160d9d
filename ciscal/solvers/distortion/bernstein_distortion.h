#ifndef CISCAL_SOLVERS_BERNSTEIN_DISTORTION_H_
#define CISCAL_SOLVERS_BERNSTEIN_DISTORTION_H_

#include <Eigen/Core>
#include <vector>

#include "ciscal/core/point_cloud.h"

namespace ciscal {

// An axis-aligned box: the volume a distortion model was fitted in.
struct Box3 {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();
};

// The smallest box holding every point of every frame (frames not empty).
Box3 BoundingBox(const std::vector<PointCloud>& frames);
// Distance from `p` to the box, 0 inside.
double DistanceOutside(const Box3& box, const Vec3& p);

// EM distortion as a tensor-product Bernstein polynomial of degree n on the
// box scaled to [0,1]^3 (u = (x - box.min) / (box.max - box.min) per axis):
//   true(x) = x + sum_{i,j,k=0..n} c_ijk B_i^n(u_x) B_j^n(u_y) B_k^n(u_z),
//   B_i^n(u) = C(n,i) u^i (1-u)^(n-i),
// so zero coefficients are the identity map, which the ridge penalty pulls
// toward. The CIS I course's method for EM tracker distortion (R. H. Taylor,
// JHU, programming assignments 1-2); polynomial fits of this kind are
// surveyed in V. Kindratenko, "A survey of electromagnetic position tracker
// calibration techniques", Virtual Reality 5, 2000. Outside the box the
// polynomial is extrapolated.
//
// The polynomial can model either map:
// - kCorrection: true = x + d(x) at the measured x, the box that of the
//   measured points (the course's way);
// - kField: measured = x + d(x) at the true x, the box that of the true
//   points: the field itself, as it distorts. A field that is a polynomial
//   has an inverse that is not one (to second order it is
//   x - d(x) + (grad d) d(x)), so the correction model cannot fit it
//   exactly at any degree. Correcting then solves x + d(x) = measured by
//   the fixed-point iteration x <- measured - d(x), which converges while
//   |grad d| < 1 (EM fields distort by a few percent).
enum class DistortionDirection { kCorrection, kField };

// "correction" or "field".
const char* DistortionDirectionName(DistortionDirection direction);

struct BernsteinDistortion {
  Box3 box;
  int degree = 0;
  // One row per basis function (index (i*(n+1)+j)*(n+1)+k), one column per
  // coordinate (mm). Empty: no correction.
  Eigen::MatrixX3d coefficients;
  DistortionDirection direction = DistortionDirection::kCorrection;

  int NumCoefficients() const { return static_cast<int>(coefficients.size()); }
  // d(x) at the points (3 x N).
  Eigen::Matrix3Xd Displacement(const Eigen::Matrix3Xd& points) const;
  // The corrected (true) positions of measured points.
  Eigen::Matrix3Xd Correct(const Eigen::Matrix3Xd& measured) const;
};

// The basis at each point (one row per column of `points`), (n+1)^3 columns.
Eigen::MatrixXd BernsteinDesignMatrix(const Box3& box, int degree,
                                      const Eigen::Matrix3Xd& points);

// The normal equations of the least-squares fit of the displacement
// (expected - measured) on a set of point pairs; they add over frames.
struct DistortionNormalEquations {
  Eigen::MatrixXd gram;  // A^T A
  Eigen::MatrixX3d rhs;  // A^T (expected - measured)
  int num_points = 0;

  DistortionNormalEquations& operator+=(const DistortionNormalEquations& o);
  DistortionNormalEquations& operator-=(const DistortionNormalEquations& o);
};

DistortionNormalEquations BernsteinNormalEquations(
    const Box3& box, int degree, const Eigen::Matrix3Xd& measured,
    const Eigen::Matrix3Xd& expected);

// Ridge-regularised least squares toward the identity map:
//   min_c (1/N) sum |A c - (expected - measured)|^2 + ridge |c|^2,
// with N the number of points, so `ridge` does not scale with the data.
// One solution per ridge weight, all positive (degree 5 has more
// coefficients than a course data set has points); the work space is shared.
std::vector<Eigen::MatrixX3d> SolveBernsteinDistortion(
    const DistortionNormalEquations& equations,
    const std::vector<double>& ridges);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_BERNSTEIN_DISTORTION_H_
