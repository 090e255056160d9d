#ifndef CISCAL_TESTS_TEST_SUPPORT_H_
#define CISCAL_TESTS_TEST_SUPPORT_H_

#include <string>

namespace ciscal {

// A fresh temporary folder, removed with its contents when destroyed.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::string& path() const { return path_; }
  // Writes `content` to path()/name and returns the full path.
  std::string Write(const std::string& name, const std::string& content) const;

 private:
  std::string path_;
};

std::string ReadFileToString(const std::string& path);

// Runs a shell command as a user would and captures what it prints.
struct CommandResult {
  int exit_code = -1;  // -1 when killed by a signal
  std::string out;     // standard output
  std::string err;     // standard error
  std::string output() const { return out + err; }
};
CommandResult RunCommand(const std::string& command);
bool PathExists(const std::string& path);

// The course's PA1 data folder: $CISCAL_DATA_DIR, or ../shared/data/pa1
// beside the project. Empty when it does not exist.
std::string CourseDataDir();

// The real NDI pivot recording (1151 4x4 files) beside the course data:
// CourseDataDir()/../real/sksurgery-pivot-1151. Empty when it does not exist.
std::string RealPivotRecordingDir();

// The course's PA2 data folder: $CISCAL_PA2_DATA_DIR, or the pa2 folder
// beside CourseDataDir(). Empty when it does not exist.
std::string Pa2DataDir();

}  // namespace ciscal

#endif  // CISCAL_TESTS_TEST_SUPPORT_H_
