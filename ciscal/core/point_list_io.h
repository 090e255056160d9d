#ifndef CISCAL_CORE_POINT_LIST_IO_H_
#define CISCAL_CORE_POINT_LIST_IO_H_

#include <string>
#include <vector>

#include "ciscal/core/point_cloud.h"

namespace ciscal {

// Readers of landmark (fiducial) lists for point-based registration.
//
// kCsv: one point a line, "x, y, z" or "label, x, y, z" (commas or white
//   space between fields), after an optional header line naming exactly
//   those columns ("x,y,z" or "label,x,y,z", any case); without a header the
//   first point line decides whether the file is labelled (4 fields) and
//   every line must then agree. Blank lines and lines starting with '#' are
//   skipped. Coordinates are taken as they are.
// kSlicerFcsv: 3D Slicer's legacy markups file (.fcsv):
//     # Markups fiducial file version = 4.13
//     # CoordinateSystem = LPS
//     # columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID
//     0,-19.9,13.9,29.4,0,0,0,1,1,1,0,F-1,,
//   The "# columns" line is required (it locates x, y, z and label); fields
//   beyond it are allowed (Slicer 5 appends two status fields).
//   CoordinateSystem is LPS or RAS (or Slicer 4's 1 or 0); without it, RAS.
// kSlicerMarkupsJson: 3D Slicer's markups JSON (.mrk.json, schema
//   markups-schema-v1.0.x): {"markups": [{"coordinateSystem": "LPS",
//   "controlPoints": [{"label": "F-1", "position": [x, y, z]}, ...]}]}; one
//   markups node; coordinateSystem LPS (the schema's default) or RAS;
//   control points whose "positionStatus" is present and not "defined" are
//   skipped (and said so in `notes`).
// kPostsJson: {"posts": [[x, y, z], ...]}, the landmarks a multi-pivot
//   digitization writes (pivot_app's "posts", in the order first visited);
//   unlabelled, coordinates as they are.
//
// Slicer's points are returned in RAS, the coordinates Slicer shows and
// sends (an LPS file has x and y negated), so that a transform between them
// and tracker points is the one Slicer applies; `coordinates` says which.
// Labels: a Slicer file whose labels are all non-empty is labelled; with an
// empty label it is taken as unlabelled (paired by order). Duplicate labels
// are refused.
enum class PointListFormat {
  kCsv,
  kSlicerFcsv,
  kSlicerMarkupsJson,
  kPostsJson
};
const char* PointListFormatName(PointListFormat format);

struct PointList {
  std::string source;
  PointListFormat format = PointListFormat::kCsv;
  PointCloud points;
  std::vector<std::string> labels;  // one per point, or empty: unlabelled
  std::string coordinates;          // e.g. "RAS (the file's LPS, x, y negated)"
  std::vector<std::string> notes;   // what was skipped, for the app to print
};

// Reads `path`: .fcsv is Slicer's fcsv; .json (also .mrk.json) is a markups
// JSON when it has "markups", a posts JSON when it has "posts"; anything
// else is CSV. Throws InputError "file:line: what was expected", also for a
// file without any point.
PointList ReadPointList(const std::string& path);

// Per-point localisation covariances (register_app --covariances): one
// line per point, an optional label first (a first field that is not a
// number), then 1 number (sigma per axis, mm: sigma^2 I), 3 (sigma_x,
// sigma_y, sigma_z: a diagonal) or 6 (xx, xy, xz, yy, yz, zz, mm^2);
// commas or white space between fields; blank and '#' lines skipped. Each
// covariance must be symmetric positive definite. Labels are all set or
// none (then the lines follow the points' order).
struct PointCovariances {
  std::string source;
  std::vector<Eigen::Matrix3d> covariances;
  std::vector<std::string> labels;  // one per line, or empty
};
PointCovariances ReadPointCovariances(const std::string& path);

// The text of `list` in `format`, 17 significant digits, that
// ReadPointList reads back as `list`: kCsv with a header ("x,y,z" or
// "label,x,y,z"); the Slicer formats in LPS (Slicer 5's default), `list`
// being RAS; kPostsJson without the labels.
std::string FormatPointList(PointListFormat format, const PointList& list);

}  // namespace ciscal

#endif  // CISCAL_CORE_POINT_LIST_IO_H_
