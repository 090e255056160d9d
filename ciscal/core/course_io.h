#ifndef CISCAL_CORE_COURSE_IO_H_
#define CISCAL_CORE_COURSE_IO_H_

#include <string>
#include <vector>

#include "ciscal/core/file_util.h"
#include "ciscal/core/point_cloud.h"

namespace ciscal {

// The building blocks of the course's file formats (PA1, PA2): a header of
// counts and the file's name, then one "x, y, z" point a line, each number
// printed as %8.2f. Readers throw InputError "file:line: what was expected"
// (TextReader); writers write the whole file or nothing.

// Field names for the messages of a frames file, e.g. {"N_G, N_frames, NAME",
// "N_G * N_frames", "G_j"}.
struct FramesFormat {
  std::string header;  // the header's fields
  std::string total;   // how the number of point lines follows from them
  std::string point;   // what one point is
};

// "N_points, N_frames, NAME", then N_frames frames of N_points points
// (empivot, em-fiducialss, EM-nav).
std::vector<PointCloud> ReadPointFrames(const std::string& path,
                                        const FramesFormat& format);
void WritePointFrames(const std::string& path,
                      const std::vector<PointCloud>& frames);
std::string PointFramesText(const std::string& path,
                            const std::vector<PointCloud>& frames);

// "N, NAME", then N points (ct-fiducials, output2).
PointCloud ReadPointList(const std::string& path, const std::string& header,
                         const std::string& point);
void WritePointList(const std::string& path, const PointCloud& points);
std::string PointListText(const std::string& path, const PointCloud& points);

// "%8.2f, %8.2f, %8.2f\n", as the course prints a point.
std::string FormatPoint(const Vec3& p);
void AppendPoints(const PointCloud& cloud, std::string* out);
// "c1, c2, ..., <base name of path>\n".
std::string CountsHeader(const std::vector<long long>& counts,
                         const std::string& path);
// Writes several files all or none: every one to a temporary file first,
// then all renamed; on a failure the temporary files and those already
// renamed are removed (an older file of such a name is then gone too).
struct FileContent {
  std::string path;
  std::string content;
};
void WriteFilesTogether(const std::vector<FileContent>& files);

}  // namespace ciscal

#endif  // CISCAL_CORE_COURSE_IO_H_
