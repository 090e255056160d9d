#ifndef CISCAL_CORE_OUTPUT_FILES_H_
#define CISCAL_CORE_OUTPUT_FILES_H_

#include <string>
#include <utility>
#include <vector>

namespace ciscal {

// Writes a set of output files (and folders of files) all or none:
//   OutputFiles out;
//   out.Add("dir/a.txt", a);            // written now, under a temporary name
//   out.AddFolder("dir/m", {{"0.txt", m0}, ...});
//   out.Commit();                       // renamed into place, together
// Until Commit, nothing is visible under the final names. A failure (an
// exception, a full disk) or the destructor removes every temporary file; a
// SIGINT, SIGTERM, SIGHUP or SIGQUIT removes them too before the process ends
// with that signal (only SIGKILL or a power cut can leave one behind). The
// temporaries sit beside their targets (a rename within one file system) and
// are named ".ciscal-XXXXXX", short whatever the target's name, so a target
// name of up to 255 bytes works. Throws InputError, naming the file, when a
// file cannot be written or renamed; Commit first refuses a folder where a
// file goes and a file where a folder goes, and should a rename still fail,
// removes the targets it had renamed, so that none of the set is left. A
// target that is a device, a FIFO, a socket or a symbolic link is refused
// (InputError) before anything is written: it is never replaced.
class OutputFiles {
 public:
  OutputFiles() = default;
  ~OutputFiles();
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;

  void Add(const std::string& path, const std::string& content);
  // A folder holding exactly these files; an existing folder at `path` is
  // replaced at Commit.
  void AddFolder(const std::string& path,
                 const std::vector<std::pair<std::string, std::string>>& files);
  void Commit();

 private:
  struct Staged {
    std::string temporary;
    std::string target;
    bool folder = false;
    int slot = -1;  // in the signal handler's table
  };
  void Discard();

  std::vector<Staged> staged_;
};

// One file, whole or absent: OutputFiles with a single file.
void WriteFileWhole(const std::string& path, const std::string& content);

// Creates `path` and its missing parents. A folder that exists already, or
// that another process creates at the same moment, is fine; a file in the way
// or a folder that cannot be created is an InputError naming it.
void CreateFolders(const std::string& path);

}  // namespace ciscal

#endif  // CISCAL_CORE_OUTPUT_FILES_H_
