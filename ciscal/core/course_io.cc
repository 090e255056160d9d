#include "ciscal/core/course_io.h"

#include <cstdio>

#include "ciscal/core/course_io_internal.h"
#include "ciscal/core/error.h"
#include "ciscal/core/file_util.h"
#include "ciscal/core/output_files.h"
#include "ciscal/core/text_reader.h"

namespace ciscal {

std::string FormatPoint(const Vec3& p) {
  char buffer[96];
  std::snprintf(buffer, sizeof(buffer), "%8.2f, %8.2f, %8.2f\n", p.x(), p.y(),
                p.z());
  return buffer;
}

void AppendPoints(const PointCloud& cloud, std::string* out) {
  for (int i = 0; i < cloud.size(); ++i) *out += FormatPoint(cloud.point(i));
}

std::string CountsHeader(const std::vector<long long>& counts,
                         const std::string& path) {
  // The reader splits the header on commas and reads it as one line: a name
  // it would refuse is refused before anything is written.
  for (const char c : BaseName(path)) {
    if (c == ',' || static_cast<unsigned char>(c) < 0x20) {
      throw InputError(
          PathForMessage(path) +
          ": a data file's name may not hold a comma or a "
          "control character (it is written into the file's "
          "header \"N, ..., NAME\", which could not be read back)");
    }
  }
  std::string header;
  for (long long count : counts) header += std::to_string(count) + ", ";
  return header + BaseName(path) + "\n";
}

std::vector<PointCloud> ReadPointFrames(const std::string& path,
                                        const FramesFormat& format) {
  TextReader reader(path);
  const auto n = reader.ReadHeader(2, format.header);
  reader.ExpectPoints(n[0] * n[1], format.total);
  std::vector<PointCloud> frames(n[1]);
  // Counts are bounded by TextReader::kMaxCount, so they fit an int.
  for (PointCloud& frame : frames) {
    frame = reader.ReadPoints(static_cast<int>(n[0]), format.point);
  }
  reader.ExpectEnd("the last frame");
  return frames;
}

std::string PointFramesText(const std::string& path,
                            const std::vector<PointCloud>& frames) {
  const auto same = [](const PointCloud& f) -> const PointCloud& { return f; };
  std::string out = CountsHeader(
      {CommonSize(frames, same), static_cast<long long>(frames.size())}, path);
  for (const PointCloud& frame : frames) AppendPoints(frame, &out);
  return out;
}

void WritePointFrames(const std::string& path,
                      const std::vector<PointCloud>& frames) {
  WriteFileAtomically(path, PointFramesText(path, frames));
}

PointCloud ReadPointList(const std::string& path, const std::string& header,
                         const std::string& point) {
  TextReader reader(path);
  const auto n = reader.ReadHeader(1, header);
  reader.ExpectPoints(n[0], header.substr(0, header.find(',')));
  PointCloud points = reader.ReadPoints(static_cast<int>(n[0]), point);
  reader.ExpectEnd("the last point");
  return points;
}

std::string PointListText(const std::string& path, const PointCloud& points) {
  std::string out = CountsHeader({points.size()}, path);
  AppendPoints(points, &out);
  return out;
}

void WritePointList(const std::string& path, const PointCloud& points) {
  WriteFileAtomically(path, PointListText(path, points));
}

void WriteFilesTogether(const std::vector<FileContent>& files) {
  OutputFiles out;
  for (const FileContent& file : files) out.Add(file.path, file.content);
  out.Commit();
}

}  // namespace ciscal
