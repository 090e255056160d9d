#include "tests/test_support.h"

#include <glog/logging.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace ciscal {

TempDir::TempDir() {
  std::string pattern =
      (std::filesystem::temp_directory_path() / "ciscal_test.XXXXXX").string();
  CHECK(mkdtemp(pattern.data()) != nullptr) << "cannot create " << pattern;
  path_ = pattern;
}

TempDir::~TempDir() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

std::string TempDir::Write(const std::string& name,
                           const std::string& content) const {
  const std::string full = path_ + "/" + name;
  std::ofstream(full, std::ios::binary) << content;
  return full;
}

std::string ReadFileToString(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  CHECK(file) << "cannot open " << path;
  std::stringstream buffer;
  buffer << file.rdbuf();
  return buffer.str();
}

CommandResult RunCommand(const std::string& command) {
  TempDir logs;
  const std::string out = logs.path() + "/out", err = logs.path() + "/err";
  const int status =
      std::system((command + " >'" + out + "' 2>'" + err + "'").c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ReadFileToString(out),
          ReadFileToString(err)};
}

bool PathExists(const std::string& path) {
  struct stat info;
  return stat(path.c_str(), &info) == 0;
}

std::string CourseDataDir() {
  const char* env = std::getenv("CISCAL_DATA_DIR");
  const std::string dir = env != nullptr ? env : CISCAL_DATA_DIR_DEFAULT;
  return PathExists(dir) ? dir : "";
}

std::string RealPivotRecordingDir() {
  const std::string course = CourseDataDir();
  if (course.empty()) return "";
  const std::string dir = course + "/../real/sksurgery-pivot-1151";
  return PathExists(dir) ? dir : "";
}

std::string Pa2DataDir() {
  const char* env = std::getenv("CISCAL_PA2_DATA_DIR");
  if (env != nullptr) return PathExists(env) ? env : "";
  const std::string pa1 = CourseDataDir();
  const std::string dir =
      (pa1.empty() ? std::string(CISCAL_DATA_DIR_DEFAULT) : pa1) + "/../pa2";
  return PathExists(dir) ? dir : "";
}

}  // namespace ciscal
