#ifndef CISCAL_BENCH_BENCH_METHODS_H_
#define CISCAL_BENCH_BENCH_METHODS_H_

#include <functional>
#include <string>
#include <vector>

#include "ciscal/core/point_cloud.h"

namespace ciscal {

// What a pivot calibration method estimates, in its own probe frame: the
// marker geometry it registers, the tip, and the post (tracker coordinates).
// The geometry is what makes tips comparable across methods whose probe
// frames differ (see TipError).
struct MethodEstimate {
  PointCloud geometry;
  Vec3 tip = Vec3::Zero();
  Vec3 post = Vec3::Zero();
};

// One entry of the benchmark's method table: a name and a function from a
// recording's raw marker frames to an estimate. A method may throw
// InputError (e.g. a degenerate fit); the harness counts that as a failure.
struct BenchMethod {
  std::string name;
  std::function<MethodEstimate(const std::vector<PointCloud>& frames)> solve;
};

// Every method the harness knows, in a fixed order.
const std::vector<BenchMethod>& AllBenchMethods();

// "all" or a comma-separated list of names; throws InputError naming the
// valid ones on an unknown name.
std::vector<BenchMethod> SelectBenchMethods(const std::string& names);

// The tip error independent of the probe frame: the estimated geometry is
// registered (Horn) onto the true one, which maps the method's probe frame
// onto the true probe frame, and the mapped tip is compared with the true
// tip. It is the error of the tip position the tracker would report with
// this calibration for a noise-free view of the markers.
double TipError(const MethodEstimate& estimate, const PointCloud& true_geometry,
                const Vec3& true_tip);

}  // namespace ciscal

#endif  // CISCAL_BENCH_BENCH_METHODS_H_
