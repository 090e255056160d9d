#ifndef CISCAL_CORE_TEXT_READER_H_
#define CISCAL_CORE_TEXT_READER_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/point_cloud.h"

namespace ciscal {

// Reads a text file of the PA1 kind: a comma-separated header, then one 3D
// point a line. Accepts LF or CRLF, tabs and extra spaces; points may be
// separated by commas or by white space. Every problem throws InputError with
// "file:line: what was expected".
class TextReader {
 public:
  // The largest count a header may hold; far above any tracker recording and
  // small enough that a typo cannot make us allocate gigabytes.
  static constexpr long long kMaxCount = 10'000'000;
  // Larger files are refused before reading.
  static constexpr long long kMaxFileBytes = 256LL << 20;

  // Reads the whole file; throws when it is missing, unreadable, empty,
  // too large or binary.
  explicit TextReader(const std::string& path);

  const std::string& path() const { return path_; }

  // Parses the header line: `num_counts` positive integers, then the
  // file's name (optional). `format` names the fields for messages, e.g.
  // "N_G, N_frames, NAME".
  std::vector<long long> ReadHeader(int num_counts, const std::string& format);

  // Checks that `num_points` point lines remain before reading any of them,
  // so that a wrong header count fails fast.
  void ExpectPoints(long long num_points, const std::string& what);

  // Reads `n` point lines as the columns of a 3xN matrix.
  PointCloud ReadPoints(int n, const std::string& what);
  Vec3 ReadPoint(const std::string& what);

  // Fails when anything but blank lines remains.
  void ExpectEnd(const std::string& what);

  // Returns the remaining lines (for free-text files) without parsing them.
  bool NextLine(std::string* line);

  [[noreturn]] void Fail(const std::string& message) const;

 private:
  // Lines left that hold more than white space.
  long long RemainingDataLines() const;

  std::string path_;
  std::vector<std::string> lines_;
  size_t next_ = 0;  // index of the next line to read
};

// Parses a decimal number that must be finite; returns false otherwise.
bool ParseFiniteDouble(const std::string& token, double* value);

// Splits `text` on `separator` and trims white space (and CR) from each part.
std::vector<std::string> SplitAndTrim(const std::string& text, char separator);

}  // namespace ciscal

#endif  // CISCAL_CORE_TEXT_READER_H_
