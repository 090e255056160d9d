#include "ciscal/solvers/spin/tool_tip_frame.h"

#include <cmath>

#include "ciscal/core/error.h"
#include "ciscal/core/string_util.h"

namespace ciscal {

Vec3 ShaftTowardMarkers(const Vec3& shaft_axis, const Vec3& tip_mm) {
  const Vec3 a = shaft_axis.normalized();
  const double along = a.dot(tip_mm);
  if (!(std::abs(along) >= 1.0)) {
    throw InputError(StringPrintf(
        "tool-tip frame: the tip lies %.3g mm from the plane through the "
        "marker origin across the shaft; expected at least 1 mm, to tell "
        "which way the shaft points toward the markers",
        std::abs(along)));
  }
  return along < 0.0 ? a : Vec3(-a);
}

Eigen::Matrix3d PlusToolTipRotation(const Vec3& shaft_axis,
                                    const Vec3& tip_mm) {
  const Vec3 s = ShaftTowardMarkers(shaft_axis, tip_mm);
  const double cos_20_deg = std::cos(20.0 * 3.14159265358979323846 / 180.0);
  const Vec3 secondary =
      std::abs(s.x()) > cos_20_deg ? Vec3::UnitY() : Vec3::UnitX();
  Eigen::Matrix3d r;
  // X is the secondary axis made orthogonal to Z; Y = Z x X is then
  // Z x secondary normalised, which keeps Y's exact zeros.
  r.col(2) = -s;
  r.col(1) = r.col(2).cross(secondary).normalized();
  r.col(0) = r.col(1).cross(r.col(2));
  return r;
}

}  // namespace ciscal
