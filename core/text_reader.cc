#include "core/text_reader.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace ciscal {
namespace {

constexpr char kWhitespace[] = " \t\r\n\v\f";

std::string Trim(const std::string& text) {
  const size_t begin = text.find_first_not_of(kWhitespace);
  if (begin == std::string::npos) return "";
  const size_t end = text.find_last_not_of(kWhitespace);
  return text.substr(begin, end - begin + 1);
}

bool IsBlank(const std::string& line) {
  return line.find_first_not_of(kWhitespace) == std::string::npos;
}

// Splits a point line on commas or, when it has none, on white space.
std::vector<std::string> SplitFields(const std::string& line) {
  if (line.find(',') != std::string::npos) return SplitAndTrim(line, ',');
  std::vector<std::string> fields;
  std::istringstream stream(line);
  std::string field;
  while (stream >> field) fields.push_back(field);
  return fields;
}

// Shortens a line for an error message.
std::string Excerpt(const std::string& line) {
  constexpr size_t kMaxShown = 60;
  std::string shown = Trim(line);
  if (shown.size() > kMaxShown) shown = shown.substr(0, kMaxShown) + "...";
  return "\"" + shown + "\"";
}

}  // namespace

std::vector<std::string> SplitAndTrim(const std::string& text, char separator) {
  std::vector<std::string> parts;
  size_t begin = 0;
  while (true) {
    const size_t end = text.find(separator, begin);
    parts.push_back(Trim(text.substr(begin, end - begin)));
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  return parts;
}

bool ParseFiniteDouble(const std::string& token, double* value) {
  if (token.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double parsed = std::strtod(token.c_str(), &end);
  if (end != token.c_str() + token.size() || errno == ERANGE ||
      !std::isfinite(parsed)) {
    return false;
  }
  *value = parsed;
  return true;
}

TextReader::TextReader(const std::string& path) : path_(path) {
  std::ifstream file(path, std::ios::binary);
  if (!file)
    throw InputError(path + ": cannot open file (missing or unreadable)");
  file.seekg(0, std::ios::end);
  const std::streamoff size = file.tellg();
  if (size < 0) throw InputError(path + ": cannot read file");
  if (size == 0) throw InputError(path + ": file is empty");
  if (size > kMaxFileBytes) {
    throw InputError(path + ": file is " + std::to_string(size) +
                     " bytes, more than the " + std::to_string(kMaxFileBytes) +
                     " a data file may have");
  }
  file.seekg(0);
  std::string content(static_cast<size_t>(size), '\0');
  if (!file.read(content.data(), size)) {
    throw InputError(path + ": cannot read file");
  }
  std::istringstream stream(content);
  std::string line;
  while (std::getline(stream, line)) {
    if (line.find('\0') != std::string::npos) {
      next_ = lines_.size();
      Fail("binary data (a NUL byte); expected a text file");
    }
    lines_.push_back(std::move(line));
  }
}

void TextReader::Fail(const std::string& message) const {
  throw InputError(path_ + ":" + std::to_string(next_ + 1) + ": " + message);
}

long long TextReader::RemainingDataLines() const {
  long long count = 0;
  for (size_t i = next_; i < lines_.size(); ++i) count += !IsBlank(lines_[i]);
  return count;
}

std::vector<long long> TextReader::ReadHeader(int num_counts,
                                              const std::string& format) {
  if (lines_.empty() || IsBlank(lines_[0])) {
    Fail("expected a header \"" + format + "\", found an empty line");
  }
  const std::vector<std::string> fields = SplitAndTrim(lines_[0], ',');
  if (static_cast<int>(fields.size()) < num_counts ||
      static_cast<int>(fields.size()) > num_counts + 1) {
    Fail("expected a header \"" + format + "\", found " + Excerpt(lines_[0]));
  }
  std::vector<long long> counts;
  for (int i = 0; i < num_counts; ++i) {
    const std::string& field = fields[i];
    errno = 0;
    char* end = nullptr;
    const long long count = std::strtoll(field.c_str(), &end, 10);
    if (field.empty() || end != field.c_str() + field.size() ||
        errno == ERANGE) {
      Fail("header field " + std::to_string(i + 1) + " of \"" + format +
           "\" must be a whole number, found \"" + field + "\"");
    }
    if (count < 1 || count > kMaxCount) {
      Fail("header field " + std::to_string(i + 1) + " of \"" + format +
           "\" must be between 1 and " + std::to_string(kMaxCount) +
           ", found " + field);
    }
    counts.push_back(count);
  }
  ++next_;
  return counts;
}

void TextReader::ExpectPoints(long long num_points, const std::string& what) {
  const long long remaining = RemainingDataLines();
  if (remaining < num_points) {
    throw InputError(path_ + ":" + std::to_string(lines_.size()) +
                     ": the header announces " + std::to_string(num_points) +
                     " point lines (" + what + ") but the file has only " +
                     std::to_string(remaining) +
                     " (truncated, or a wrong count in the header)");
  }
  if (remaining > num_points) {
    throw InputError(path_ + ":1: the header announces " +
                     std::to_string(num_points) + " point lines (" + what +
                     ") but the file has " + std::to_string(remaining) +
                     " (a wrong count in the header?)");
  }
}

Vec3 TextReader::ReadPoint(const std::string& what) {
  while (next_ < lines_.size() && IsBlank(lines_[next_])) ++next_;
  if (next_ >= lines_.size()) {
    Fail("expected a point \"x, y, z\" (" + what + "), found the end of file");
  }
  const std::string& line = lines_[next_];
  const std::vector<std::string> fields = SplitFields(line);
  if (fields.size() != 3) {
    Fail("expected 3 numbers \"x, y, z\" (" + what + "), found " +
         std::to_string(fields.size()) + " fields in " + Excerpt(line));
  }
  Vec3 point;
  for (int i = 0; i < 3; ++i) {
    if (!ParseFiniteDouble(fields[i], &point[i])) {
      Fail("expected a finite number (" + what + "), found \"" +
           (fields[i].size() > 40 ? fields[i].substr(0, 40) + "..."
                                  : fields[i]) +
           "\"");
    }
  }
  ++next_;
  return point;
}

PointCloud TextReader::ReadPoints(int n, const std::string& what) {
  Eigen::Matrix3Xd points(3, n);
  for (int i = 0; i < n; ++i) points.col(i) = ReadPoint(what);
  return PointCloud(std::move(points));
}

void TextReader::ExpectEnd(const std::string& what) {
  while (next_ < lines_.size() && IsBlank(lines_[next_])) ++next_;
  if (next_ < lines_.size()) {
    Fail("expected the end of file after " + what + ", found " +
         Excerpt(lines_[next_]));
  }
}

bool TextReader::NextLine(std::string* line) {
  if (next_ >= lines_.size()) return false;
  *line = lines_[next_++];
  return true;
}

}  // namespace ciscal
