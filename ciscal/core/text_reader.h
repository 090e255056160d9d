#ifndef CISCAL_CORE_TEXT_READER_H_
#define CISCAL_CORE_TEXT_READER_H_

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ciscal/core/point_cloud.h"

namespace ciscal {

// Reads a text file of the PA1 kind: a comma-separated header, then one 3D
// point a line. Accepts LF, CRLF or CR line ends, a UTF-8 byte order mark,
// tabs and extra spaces; points may be separated by commas or by white space.
// Every problem throws InputError with "file:line: what was expected", on one
// printable line (bytes outside printable ASCII are shown as \xNN).
class TextReader {
 public:
  // The largest count a header may hold; far above any tracker recording and
  // small enough that a typo cannot make us allocate gigabytes.
  static constexpr long long kMaxCount = 10'000'000;
  // Larger files are refused before reading.
  static constexpr long long kMaxFileBytes = 256LL << 20;
  // Coordinates are millimetres; beyond 1000 km a value is no measurement,
  // and its square would overflow the solvers' sums.
  static constexpr double kMaxAbsCoordinate = 1e9;

  // Reads the whole file; throws when it is missing, a folder, unreadable,
  // too large, binary or UTF-16. An empty file is refused by ReadHeader.
  explicit TextReader(const std::string& path);
  // Reads only the file's first `max_bytes` (e.g. to look at its header).
  TextReader(const std::string& path, long long max_bytes);

  const std::string& path() const { return path_; }

  // Parses the header line: `num_counts` positive integers, then the
  // file's name (optional). `format` names the fields for messages, e.g.
  // "N_G, N_frames, NAME".
  std::vector<long long> ReadHeader(int num_counts, const std::string& format);

  // Checks that exactly `num_points` point lines remain before reading any of
  // them, so that a wrong header count fails fast, before allocating.
  void ExpectPoints(long long num_points, const std::string& what);

  // Reads `n` point lines as the columns of a 3xN matrix.
  PointCloud ReadPoints(int n, const std::string& what);
  Vec3 ReadPoint(const std::string& what);

  // Parses "x, y, z" (or "x y z") from `text`, failing on the current line.
  Vec3 ParsePoint(const std::string& text, const std::string& what) const;

  // Fails when anything but blank lines remains.
  void ExpectEnd(const std::string& what);

  // Returns the next line without its line end (for free-text files); false
  // at the end of the file.
  bool NextLine(std::string* line);

  // Throws InputError "path:line: message" for the line read last.
  [[noreturn]] void Fail(const std::string& message) const;

 private:
  // Like NextLine, skipping lines that hold only white space.
  bool NextDataLine(std::string* line);

  std::string path_;
  std::string content_;
  size_t pos_ = 0;              // offset of the next unread line
  long long current_line_ = 0;  // 1-based number of the line read last
};

// The counts of `path`'s header, as TextReader::ReadHeader parses them, from
// its first 64 KiB only: the counts of a data set's files can then be
// compared before any of them is parsed (180 MB of input used to take 20 s
// and 1.9 GB before a count mismatch was found). Nothing when the first line
// does not end within those bytes; ReadHeader then reports it.
std::optional<std::vector<long long>> PeekHeader(const std::string& path,
                                                 int num_counts,
                                                 const std::string& format);

// Parses a decimal number ([+-] digits [. digits] [e [+-] digits]) that must
// be finite; returns false otherwise, also for what strtod alone would take
// but the formats do not define: hex floats, inf, nan, leading white space.
// Values too small for a double read as their rounded value (0).
bool ParseFiniteDouble(const std::string& token, double* value);

// Parses a whole number of decimal digits only (no sign, no white space)
// that fits 64 bits; returns false otherwise.
bool ParseUnsignedInteger(const std::string& token, uint64_t* value);

// Splits `text` on `separator` and trims white space (and CR) from each part;
// only the first `max_parts` parts are kept (the rest is not split).
std::vector<std::string> SplitAndTrim(const std::string& text, char separator,
                                      size_t max_parts = SIZE_MAX);

// `text` trimmed, cut to `max_chars` and quoted, with bytes outside printable
// ASCII shown as \xNN, for one-line error messages.
std::string QuoteForMessage(const std::string& text, size_t max_chars = 60);

// `path` as it is when it is printable ASCII, else quoted with the other
// bytes shown as \xNN: a file name's newline or terminal escape must not
// reach the terminal raw.
std::string PathForMessage(const std::string& path);

// The raw bytes of `path`: all of them, refusing a file over `max_bytes`, or
// with `keep_first` only its first `max_bytes` (a header followed by binary
// data). Throws InputError for a missing file, a folder or anything else
// that is not a regular file (a FIFO would block open() forever; `expected`
// names what was wanted, e.g. "a data file") or a read error.
std::string ReadFileBytes(const std::string& path, const std::string& expected,
                          long long max_bytes, bool keep_first = false);

}  // namespace ciscal

#endif  // CISCAL_CORE_TEXT_READER_H_
