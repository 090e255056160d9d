#ifndef CISCAL_SOLVERS_TOOL_TIP_FRAME_H_
#define CISCAL_SOLVERS_TOOL_TIP_FRAME_H_

#include <Eigen/Core>

#include "ciscal/core/point_cloud.h"

namespace ciscal {

// The full tool-tip frame from a pivot (the tip t in the tool frame) and a
// spin calibration (the shaft axis a in the tool frame, either sign), in
// PLUS's convention (vtkIGSIOSpinCalibrationAlgo's "needle orientation
// protocol", as PLUS and SlicerIGT write StylusTipToStylus): the rotation R
// of the tip-to-tool transform [R t] has
//   -Z = R (0, 0, -1) = s, the shaft axis from the tip toward the marker
//        origin: s = +-a with s . t < 0 (t points from the marker origin to
//        the tip);
//    X = R (1, 0, 0) = the tool's X made orthogonal to the shaft,
//        (x - (x . s) s) / |...|, or the tool's Y so made when the shaft is
//        within 20 degrees of the tool's X (|s . x| > cos 20 deg);
//    Y = Z x X (right-handed).
// PLUS's flip of a wrongly signed eigenvector turns the frame 180 degrees
// about its Y when it used the tool's Y: its X is then minus the projected
// Y, depending on the sign its eigensolver returned. Here X is always the
// projected axis itself.
//
// Throws InputError when the tip lies within 1 mm of the plane through the
// marker origin across the shaft (|a . t| < 1 mm): which way the shaft
// points toward the markers cannot be told.
Eigen::Matrix3d PlusToolTipRotation(const Vec3& shaft_axis, const Vec3& tip_mm);

// The shaft axis signed as PLUS's -Z: from the tip toward the marker origin
// (throws as PlusToolTipRotation).
Vec3 ShaftTowardMarkers(const Vec3& shaft_axis, const Vec3& tip_mm);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_TOOL_TIP_FRAME_H_
