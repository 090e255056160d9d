#ifndef CISCAL_TESTS_NDI_FIXTURE_H_
#define CISCAL_TESTS_NDI_FIXTURE_H_

// Small files in NDI ToolTracker's CSV layout
// (ciscal/core/ndi_tooltracker_csv.h), for the reader's tests and the bad-input
// catalogue.

#include <string>

#include "ciscal/core/point_cloud.h"

namespace ciscal {

// Tool names as ToolTracker writes them, and its value for "lost".
inline constexpr char kNdiTool1[] = "Port 1: NDI 8700449  s/n:34800017";
inline constexpr char kNdiTool2[] = "Port 2: NDI 8700338  s/n:34800042";
inline constexpr char kNdiLost[] = "-3.697314E+028";

// The header row for tools 1 (and 2), padded to `width` fields.
std::string NdiHeaderRow(int num_tools, int width);

// One tool's fields of a row: tracked (rotation about z by `deg`,
// translation t, markers (0,0,0), (50,0,0), (0,30,0), (10,10,40) in the tool
// frame) or lost ("Too Few Markers", 20 marker blocks of lost values).
std::string NdiToolFields(const char* tool, int frame, bool ok, double deg = 0,
                          const Vec3& t = Vec3(100, 200, -1500));

// `row` padded to `width` fields, with its line end.
std::string NdiPadded(const std::string& row, int width);

// A good one-tool file: frames 1..num_frames, tracked, turning about z.
std::string NdiOneToolFile(int num_frames);

}  // namespace ciscal

#endif  // CISCAL_TESTS_NDI_FIXTURE_H_
