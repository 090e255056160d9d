#include "ciscal/solvers/pivot/pivot_sphere.h"

#include <glog/logging.h>

#include <Eigen/QR>

#include "ciscal/core/error.h"
#include "ciscal/solvers/pivot/pivot_algebraic.h"

namespace ciscal {
namespace {

// Rank threshold of the stacked system, relative to its largest pivot.
constexpr double kRankThreshold = 1e-9;

}  // namespace

PivotResult SolvePivotSphere(const std::vector<PointCloud>& frames,
                             const std::vector<Rigid3>& poses,
                             const PivotOptions& options) {
  CHECK_EQ(frames.size(), poses.size());
  const double spread = CheckPivotPoses(poses, options);
  const int num_frames = static_cast<int>(frames.size());
  const int num_markers = frames[0].size();
  Vec3 reference = Vec3::Zero();
  for (const PointCloud& frame : frames) reference += frame.Centroid();
  reference /= num_frames;

  Eigen::MatrixXd a =
      Eigen::MatrixXd::Zero(num_frames * num_markers, 3 + num_markers);
  Eigen::VectorXd b(num_frames * num_markers);
  for (int k = 0; k < num_frames; ++k) {
    CHECK_EQ(frames[k].size(), num_markers);
    for (int j = 0; j < num_markers; ++j) {
      const Vec3 x = frames[k].point(j) - reference;
      const int row = k * num_markers + j;
      a.block<1, 3>(row, 0) = 2.0 * x.transpose();
      a(row, 3 + j) = 1.0;
      b[row] = x.squaredNorm();
    }
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  qr.setThreshold(kRankThreshold);
  if (qr.rank() < a.cols()) {
    throw InputError(
        "sphere fitting is degenerate: the markers' trajectories do not "
        "determine a centre; pivot the tool in two directions");
  }
  PivotResult result;
  result.post = reference + qr.solve(b).head<3>();
  for (const Rigid3& pose : poses) result.tip += pose.inverse() * result.post;
  result.tip /= num_frames;
  result.rotation_spread_deg = spread;
  ComputePivotResiduals(poses, &result);
  return result;
}

}  // namespace ciscal
