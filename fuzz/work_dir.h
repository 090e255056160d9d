#ifndef CISCAL_FUZZ_WORK_DIR_H_
#define CISCAL_FUZZ_WORK_DIR_H_

#include <glog/logging.h>
#include <stdlib.h>

#include <filesystem>
#include <string>

namespace ciscal {

// A private folder for one fuzzing process, removed with it at exit: the
// readers take paths, so each input is written to a file first.
class WorkDir {
 public:
  WorkDir() {
    path_ = (std::filesystem::temp_directory_path() / "ciscal_fuzz.XXXXXX")
                .string();
    CHECK(mkdtemp(path_.data()) != nullptr) << "cannot create " << path_;
  }
  ~WorkDir() { std::filesystem::remove_all(path_); }
  WorkDir(const WorkDir&) = delete;
  WorkDir& operator=(const WorkDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace ciscal

#endif  // CISCAL_FUZZ_WORK_DIR_H_
