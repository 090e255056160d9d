#include "core/course_io.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>

#include "core/error.h"
#include "core/text_reader.h"

namespace ciscal {

std::string BaseName(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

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

void WritePointFrames(const std::string& path,
                      const std::vector<PointCloud>& frames) {
  const auto same = [](const PointCloud& f) -> const PointCloud& { return f; };
  std::string out = CountsHeader(
      {CommonSize(frames, same), static_cast<long long>(frames.size())}, path);
  for (const PointCloud& frame : frames) AppendPoints(frame, &out);
  WriteFileAtomically(path, out);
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

void WriteFileAtomically(const std::string& path, const std::string& content) {
  WriteFilesTogether({{path, content}});
}

void WriteFilesTogether(const std::vector<FileContent>& files) {
  std::vector<std::string> temps;
  const auto fail = [&temps](const std::string& path, const char* what,
                             size_t renamed) {
    for (size_t i = renamed; i < temps.size(); ++i) {
      std::remove(temps[i].c_str());
    }
    throw InputError(path + ": " + what);
  };
  // mkstemp creates files 0600; give them the mode a plain create would.
  const mode_t mask = umask(0);
  umask(mask);
  for (const FileContent& file : files) {
    std::string temp = file.path + ".tmp.XXXXXX";
    const int fd = mkstemp(temp.data());
    if (fd < 0) fail(file.path, "cannot create file", 0);
    temps.push_back(temp);
    fchmod(fd, 0666 & ~mask);
    const bool written = write(fd, file.content.data(), file.content.size()) ==
                         static_cast<ssize_t>(file.content.size());
    const bool closed = close(fd) == 0;
    if (!written || !closed) fail(file.path, "cannot write file", 0);
  }
  for (size_t i = 0; i < files.size(); ++i) {
    if (std::rename(temps[i].c_str(), files[i].path.c_str()) != 0) {
      // Take back the ones already in place: all or none.
      for (size_t j = 0; j < i; ++j) std::remove(files[j].path.c_str());
      fail(files[i].path, "cannot write file", i);
    }
  }
}

}  // namespace ciscal
