#ifndef CISCAL_CALIB_PIVOT_REPORT_HTML_H_
#define CISCAL_CALIB_PIVOT_REPORT_HTML_H_

#include <string>
#include <vector>

#include "ciscal/calib/pivot_calibration.h"
#include "ciscal/calib/pivot_recording.h"
#include "ciscal/core/point_cloud.h"

namespace ciscal {

// The calibration as one self-contained HTML page for people (inline SVG
// and CSS; no script, nothing fetched): what was calibrated, tip and post
// with their 95% regions, the residual per frame over time with the
// rejected, static and transit frames marked and the loss scale, the
// rotation coverage (shaft directions and the rotation about each tool
// axis), the 95% regions of tip and post on the coordinate planes, and the
// verdict with what to do next. Every text from the recording is escaped.
std::string PivotReportHtml(const PivotRecording& recording,
                            const PivotCalibration& calibration);

// The rotation about each tool axis over `poses` (tool to tracker), as
// pivot_live measures it (ciscal/live/live_pivot.h): the range of each
// component of the rotation vectors log(R_0^T R_k), in the first pose's
// tool frame; `hint` names the axis with the least range when it is below
// `hint_ratio` times the largest ("rotate more about the tool's x axis"),
// else is empty.
struct ToolAxisRotation {
  Vec3 range_deg = Vec3::Zero();  // about the tool's x, y, z
  std::string hint;
};
ToolAxisRotation MeasureToolAxisRotation(const std::vector<Rigid3>& poses,
                                         double hint_ratio = 0.5);

}  // namespace ciscal

#endif  // CISCAL_CALIB_PIVOT_REPORT_HTML_H_
