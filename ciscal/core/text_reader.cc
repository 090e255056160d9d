#include "ciscal/core/text_reader.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "ciscal/core/error.h"

namespace ciscal {
namespace {

constexpr char kWhitespace[] = " \t\r\n\v\f";

std::string Trim(const std::string& text) {
  const size_t begin = text.find_first_not_of(kWhitespace);
  if (begin == std::string::npos) return "";
  const size_t end = text.find_last_not_of(kWhitespace);
  return text.substr(begin, end - begin + 1);
}

// Whether text[begin, end) holds only white space.
bool IsBlank(const std::string& text, size_t begin, size_t end) {
  for (size_t i = begin; i < end; ++i) {
    if (std::memchr(kWhitespace, text[i], sizeof(kWhitespace) - 1) == nullptr) {
      return false;
    }
  }
  return true;
}

bool IsBlank(const std::string& line) { return IsBlank(line, 0, line.size()); }

// The line starting at `begin` ends at the returned offset (its line end
// excluded); *next is set to the start of the following line. A line ends at
// LF, CRLF or a lone CR.
size_t LineEnd(const std::string& text, size_t begin, size_t* next) {
  const size_t end = text.find_first_of("\r\n", begin);
  if (end == std::string::npos) {
    *next = text.size();
    return text.size();
  }
  const bool crlf =
      text[end] == '\r' && end + 1 < text.size() && text[end + 1] == '\n';
  *next = end + (crlf ? 2 : 1);
  return end;
}

bool IsSpace(char c) {
  return std::memchr(kWhitespace, c, sizeof(kWhitespace) - 1) != nullptr;
}

// The number of fields of a point line: comma-separated or, when it has no
// comma, white-space separated. Counted without splitting, so that a line of
// a hundred million fields costs nothing (split into strings it took 19
// times the file's size).
size_t CountFields(const std::string& line) {
  if (line.find(',') != std::string::npos) {
    return std::count(line.begin(), line.end(), ',') + 1;
  }
  size_t count = 0;
  for (size_t i = 0; i < line.size(); ++i) {
    count += !IsSpace(line[i]) && (i == 0 || IsSpace(line[i - 1]));
  }
  return count;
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

// Whether `token` is a decimal number as the formats write them:
// [+-] digits [. digits] [e|E [+-] digits], with digits on at least one side
// of the point. strtod also takes hex floats (0x1p3), "inf", "infinity" and
// "nan(...)", none of which a tracker writes; a hex float in a calbody once
// moved the optical post by 3 mm unnoticed.
bool IsDecimalNumber(const std::string& token) {
  size_t i = 0;
  const size_t n = token.size();
  const auto digits = [&] {
    const size_t begin = i;
    while (i < n && token[i] >= '0' && token[i] <= '9') ++i;
    return i - begin;
  };
  if (i < n && (token[i] == '+' || token[i] == '-')) ++i;
  size_t mantissa = digits();
  if (i < n && token[i] == '.') {
    ++i;
    mantissa += digits();
  }
  if (mantissa == 0) return false;
  if (i < n && (token[i] == 'e' || token[i] == 'E')) {
    ++i;
    if (i < n && (token[i] == '+' || token[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  return i == n;
}

bool StartsWith(const std::string& text, const char* prefix) {
  return text.compare(0, std::strlen(prefix), prefix) == 0;
}

}  // namespace

namespace {

// text[begin, end) with bytes outside printable ASCII shown as \xNN.
std::string Escape(const std::string& text, size_t begin, size_t end) {
  std::string shown;
  for (size_t i = begin; i < end; ++i) {
    const unsigned char c = text[i];
    if (c >= 0x20 && c < 0x7f) {
      shown += static_cast<char>(c);
    } else {
      char escaped[8];
      std::snprintf(escaped, sizeof(escaped), "\\x%02X", c);
      shown += escaped;
    }
  }
  return shown;
}

}  // namespace

std::string QuoteForMessage(const std::string& text, size_t max_chars) {
  // Trimmed by offsets: copying a 256 MiB line to show 60 bytes of it is
  // what made a long line cost gigabytes.
  const size_t begin = text.find_first_not_of(kWhitespace);
  if (begin == std::string::npos) return "\"\"";
  const size_t end = text.find_last_not_of(kWhitespace) + 1;
  const bool cut = end - begin > max_chars;
  return "\"" + Escape(text, begin, cut ? begin + max_chars : end) +
         (cut ? "..." : "") + "\"";
}

std::string PathForMessage(const std::string& path) {
  for (const char c : path) {
    const unsigned char byte = c;
    if (byte < 0x20 || byte >= 0x7f) {
      return "\"" + Escape(path, 0, path.size()) + "\"";
    }
  }
  return path;
}

std::vector<std::string> SplitAndTrim(const std::string& text, char separator,
                                      size_t max_parts) {
  std::vector<std::string> parts;
  size_t begin = 0;
  while (parts.size() < max_parts) {
    const size_t end = text.find(separator, begin);
    parts.push_back(Trim(text.substr(begin, end - begin)));
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  return parts;
}

bool ParseFiniteDouble(const std::string& token, double* value) {
  if (!IsDecimalNumber(token)) return false;
  errno = 0;
  char* end = nullptr;
  const double parsed = std::strtod(token.c_str(), &end);
  // ERANGE with a tiny result is underflow: the rounded value is right.
  const bool overflow = errno == ERANGE && std::fabs(parsed) > DBL_MIN;
  if (end != token.c_str() + token.size() || overflow ||
      !std::isfinite(parsed)) {
    return false;
  }
  *value = parsed;
  return true;
}

bool ParseUnsignedInteger(const std::string& token, uint64_t* value) {
  if (token.empty() ||
      token.find_first_not_of("0123456789") != std::string::npos) {
    return false;
  }
  errno = 0;
  const unsigned long long parsed = std::strtoull(token.c_str(), nullptr, 10);
  if (errno == ERANGE) return false;
  *value = parsed;
  return true;
}

std::string ReadFileBytes(const std::string& path, const std::string& expected,
                          long long max_bytes, bool keep_first) {
  const std::string shown = PathForMessage(path);
  struct stat info;
  if (stat(path.c_str(), &info) != 0) {
    throw InputError(shown + ": cannot open file: " + std::strerror(errno));
  }
  if (S_ISDIR(info.st_mode)) {
    throw InputError(shown + ": is a folder, expected " + expected);
  }
  // Opening a FIFO blocks until a writer comes, forever; a device has no
  // size. Only a regular file is read.
  if (!S_ISREG(info.st_mode)) {
    throw InputError(shown + ": is not a regular file (" +
                     (S_ISFIFO(info.st_mode)   ? "a FIFO"
                      : S_ISCHR(info.st_mode)  ? "a character device"
                      : S_ISBLK(info.st_mode)  ? "a block device"
                      : S_ISSOCK(info.st_mode) ? "a socket"
                                               : "a special file") +
                     "), expected " + expected);
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    throw InputError(shown + ": cannot open file: " + std::strerror(errno));
  }
  file.seekg(0, std::ios::end);
  std::streamoff size = file.tellg();
  if (size < 0) throw InputError(shown + ": cannot read file");
  if (size > max_bytes) {
    if (!keep_first) {
      throw InputError(shown + ": file is " + std::to_string(size) +
                       " bytes, more than the " + std::to_string(max_bytes) +
                       " " + expected + " may have");
    }
    size = max_bytes;
  }
  file.seekg(0);
  std::string content(static_cast<size_t>(size), '\0');
  if (!file.read(content.data(), size)) {
    throw InputError(shown + ": cannot read file");
  }
  return content;
}

TextReader::TextReader(const std::string& path) : TextReader(path, -1) {}

TextReader::TextReader(const std::string& path, long long max_bytes)
    : path_(path),
      content_(ReadFileBytes(path, "a data file",
                             max_bytes < 0 ? kMaxFileBytes : max_bytes,
                             /*keep_first=*/max_bytes >= 0)) {
  if (StartsWith(content_, "\xFF\xFE") || StartsWith(content_, "\xFE\xFF")) {
    current_line_ = 1;
    Fail("UTF-16 text; expected ASCII or UTF-8 (save it as plain text)");
  }
  const size_t nul = content_.find('\0');
  if (nul != std::string::npos) {
    std::string line;
    while (pos_ <= nul && NextLine(&line)) {
    }
    Fail("binary data (a NUL byte); expected a text file");
  }
  // A UTF-8 byte order mark, as some editors write, is not part of the data.
  if (StartsWith(content_, "\xEF\xBB\xBF")) pos_ = 3;
}

void TextReader::Fail(const std::string& message) const {
  throw InputError(PathForMessage(path_) + ":" +
                   std::to_string(std::max(current_line_, 1LL)) + ": " +
                   message);
}

bool TextReader::NextLine(std::string* line) {
  if (pos_ >= content_.size()) return false;
  size_t next = 0;
  const size_t end = LineEnd(content_, pos_, &next);
  line->assign(content_, pos_, end - pos_);
  pos_ = next;
  ++current_line_;
  return true;
}

bool TextReader::NextDataLine(std::string* line) {
  while (NextLine(line)) {
    if (!IsBlank(*line)) return true;
  }
  return false;
}

std::vector<long long> TextReader::ReadHeader(int num_counts,
                                              const std::string& format) {
  std::string line;
  if (!NextLine(&line)) {
    Fail("the file is empty; expected a header \"" + format + "\"");
  }
  if (IsBlank(line)) {
    Fail("expected a header \"" + format + "\", found an empty line");
  }
  // Counted before splitting (see CountFields).
  const size_t num_fields = std::count(line.begin(), line.end(), ',') + 1;
  if (num_fields < static_cast<size_t>(num_counts) ||
      num_fields > static_cast<size_t>(num_counts) + 1) {
    Fail("expected a header \"" + format + "\", found " +
         QuoteForMessage(line));
  }
  const std::vector<std::string> fields = SplitAndTrim(line, ',');
  std::vector<long long> counts;
  for (int i = 0; i < num_counts; ++i) {
    const std::string& field = fields[i];
    errno = 0;
    char* end = nullptr;
    const long long count = std::strtoll(field.c_str(), &end, 10);
    if (field.empty() || end != field.c_str() + field.size()) {
      // Without commas a one-count header reads as one field: say what the
      // header should look like rather than which field is wrong.
      if (line.find(',') == std::string::npos) {
        Fail("expected a header \"" + format + "\", found " +
             QuoteForMessage(line));
      }
      Fail("header field " + std::to_string(i + 1) + " of \"" + format +
           "\" must be a whole number, found " + QuoteForMessage(field));
    }
    if (errno == ERANGE || count < 1 || count > kMaxCount) {
      Fail("header field " + std::to_string(i + 1) + " of \"" + format +
           "\" must be between 1 and " + std::to_string(kMaxCount) +
           ", found " + QuoteForMessage(field));
    }
    counts.push_back(count);
  }
  return counts;
}

std::optional<std::vector<long long>> PeekHeader(const std::string& path,
                                                 int num_counts,
                                                 const std::string& format) {
  constexpr long long kPeekBytes = 64 << 10;
  TextReader reader(path, kPeekBytes);
  std::string line;
  // The first line must end within the bytes read, or its counts may be cut.
  if (!reader.NextLine(&line) || !reader.NextLine(&line)) return std::nullopt;
  return TextReader(path, kPeekBytes).ReadHeader(num_counts, format);
}

void TextReader::ExpectPoints(long long num_points, const std::string& what) {
  // Counts without moving the cursor, so nothing is read or allocated yet.
  long long remaining = 0;
  long long last_line = current_line_;
  for (size_t pos = pos_; pos < content_.size();) {
    size_t next = 0;
    const size_t end = LineEnd(content_, pos, &next);
    ++last_line;
    remaining += !IsBlank(content_, pos, end);
    pos = next;
  }
  if (remaining < num_points) {
    throw InputError(PathForMessage(path_) + ":" +
                     std::to_string(std::max(last_line, 1LL)) +
                     ": the header announces " + std::to_string(num_points) +
                     " point lines (" + what + ") but the file has only " +
                     std::to_string(remaining) +
                     " (truncated, or a wrong count in the header)");
  }
  if (remaining > num_points) {
    throw InputError(PathForMessage(path_) + ":1: the header announces " +
                     std::to_string(num_points) + " point lines (" + what +
                     ") but the file has " + std::to_string(remaining) +
                     " (a wrong count in the header?)");
  }
}

Vec3 TextReader::ParsePoint(const std::string& text,
                            const std::string& what) const {
  const size_t num_fields = CountFields(text);
  if (num_fields != 3) {
    Fail("expected 3 numbers \"x, y, z\" (" + what + "), found " +
         std::to_string(num_fields) + " fields in " + QuoteForMessage(text));
  }
  const std::vector<std::string> fields = SplitFields(text);
  Vec3 point;
  for (int i = 0; i < 3; ++i) {
    if (!ParseFiniteDouble(fields[i], &point[i])) {
      Fail("expected a finite number (" + what + "), found " +
           QuoteForMessage(fields[i], 40));
    }
    if (std::fabs(point[i]) > kMaxAbsCoordinate) {
      Fail("expected a coordinate within +-1e9 mm (" + what + "), found " +
           QuoteForMessage(fields[i], 40));
    }
  }
  return point;
}

Vec3 TextReader::ReadPoint(const std::string& what) {
  std::string line;
  if (!NextDataLine(&line)) {
    Fail("expected a point \"x, y, z\" (" + what + "), found the end of file");
  }
  return ParsePoint(line, what);
}

PointCloud TextReader::ReadPoints(int n, const std::string& what) {
  Eigen::Matrix3Xd points(3, n);
  for (int i = 0; i < n; ++i) points.col(i) = ReadPoint(what);
  return PointCloud(std::move(points));
}

void TextReader::ExpectEnd(const std::string& what) {
  std::string line;
  if (NextDataLine(&line)) {
    Fail("expected the end of file after " + what + ", found " +
         QuoteForMessage(line));
  }
}

}  // namespace ciscal
