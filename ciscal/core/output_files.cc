#include "ciscal/core/output_files.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "ciscal/core/error.h"
#include "ciscal/core/text_reader.h"

namespace ciscal {
namespace {

// ---- the temporaries a signal must remove ---------------------------------
// A fixed table, so that the handler reads only memory that is never freed;
// a slot's path is written before its state makes it visible.

constexpr int kSlots = 64;
constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};

struct Slot {
  volatile sig_atomic_t state = 0;  // 0 free, 1 file, 2 folder
  char path[PATH_MAX] = {};
};
Slot slots[kSlots];

// Removes a folder's entries and the folder with async-signal-safe calls
// only (getdents64, unlinkat, rmdir; no opendir, no allocation). The folders
// are our own temporaries, holding plain files.
void RemoveFolderInHandler(const char* path) {
  const int fd = open(path, O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    alignas(8) char buffer[4096];
    for (int pass = 0; pass < 1000; ++pass) {
      lseek(fd, 0, SEEK_SET);
      const long bytes = syscall(SYS_getdents64, fd, buffer, sizeof(buffer));
      if (bytes <= 0) break;
      int removed = 0;
      for (long offset = 0; offset < bytes;) {
        // struct linux_dirent64: ino (8), off (8), reclen (2), type (1), name.
        unsigned short length = 0;
        std::memcpy(&length, buffer + offset + 16, sizeof(length));
        const char* name = buffer + offset + 19;
        if (std::strcmp(name, ".") != 0 && std::strcmp(name, "..") != 0) {
          removed += unlinkat(fd, name, 0) == 0;
        }
        offset += length;
      }
      if (removed == 0) break;
    }
    close(fd);
  }
  rmdir(path);
}

extern "C" void RemoveTemporariesAndDie(int signal_number) {
  for (Slot& slot : slots) {
    if (slot.state == 1) unlink(slot.path);
    if (slot.state == 2) RemoveFolderInHandler(slot.path);
  }
  ::signal(signal_number, SIG_DFL);
  raise(signal_number);
}

void InstallHandlerOnce() {
  static bool installed = false;
  if (installed) return;
  installed = true;
  for (const int signal_number : kSignals) {
    struct sigaction previous;
    if (sigaction(signal_number, nullptr, &previous) != 0) continue;
    // Leave an ignored signal ignored and a program's own handler alone.
    if (previous.sa_handler != SIG_DFL) continue;
    struct sigaction action = {};
    action.sa_handler = RemoveTemporariesAndDie;
    sigemptyset(&action.sa_mask);
    sigaction(signal_number, &action, nullptr);
  }
}

// Blocks the handled signals while a temporary is created and registered, so
// that none can exist unregistered.
class SignalsBlocked {
 public:
  SignalsBlocked() {
    sigset_t set;
    sigemptyset(&set);
    for (const int signal_number : kSignals) sigaddset(&set, signal_number);
    sigprocmask(SIG_BLOCK, &set, &previous_);
  }
  ~SignalsBlocked() { sigprocmask(SIG_SETMASK, &previous_, nullptr); }

 private:
  sigset_t previous_;
};

int Register(const std::string& path, bool folder) {
  for (int i = 0; i < kSlots; ++i) {
    if (slots[i].state != 0) continue;
    if (path.size() >= sizeof(slots[i].path)) return -1;
    std::memcpy(slots[i].path, path.c_str(), path.size() + 1);
    slots[i].state = folder ? 2 : 1;
    return i;
  }
  return -1;  // more than kSlots at once: still removed on failure
}

void Unregister(int slot) {
  if (slot >= 0) slots[slot].state = 0;
}

// ---- files
// -------------------------------------------------------------------

std::string Folder(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

[[noreturn]] void Fail(const std::string& path, const std::string& what,
                       int error) {
  throw InputError(PathForMessage(path) + ": " + what + ": " +
                   std::strerror(error));
}

// Only a regular file (or a folder, for a folder) is replaced: a device, a
// FIFO or a symbolic link at the target is someone else's, and a rename over
// it would destroy it.
void RefuseSpecialTarget(const std::string& path, bool folder) {
  struct stat info;
  if (lstat(path.c_str(), &info) != 0) return;  // a new name
  const char* kind = S_ISLNK(info.st_mode)    ? "a symbolic link"
                     : S_ISCHR(info.st_mode)  ? "a character device"
                     : S_ISBLK(info.st_mode)  ? "a block device"
                     : S_ISFIFO(info.st_mode) ? "a FIFO"
                     : S_ISSOCK(info.st_mode) ? "a socket"
                                              : nullptr;
  if (kind == nullptr) return;
  throw InputError(PathForMessage(path) + ": is " + kind + ", not a " +
                   (folder ? "folder" : "regular file") +
                   "; refusing to replace it (choose another output)");
}

void WriteAll(int fd, const std::string& content, const std::string& target) {
  size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : ENOSPC;
      close(fd);
      Fail(target, "cannot write file", error);
    }
    done += static_cast<size_t>(n);
  }
  if (close(fd) != 0) Fail(target, "cannot write file", errno);
}

mode_t CurrentUmask() {
  const mode_t mask = umask(0);
  umask(mask);
  return mask;
}

}  // namespace

OutputFiles::~OutputFiles() { Discard(); }

void OutputFiles::Discard() {
  for (const Staged& staged : staged_) {
    std::error_code ignored;
    std::filesystem::remove_all(staged.temporary, ignored);
    Unregister(staged.slot);
  }
  staged_.clear();
}

void OutputFiles::Add(const std::string& path, const std::string& content) {
  RefuseSpecialTarget(path, /*folder=*/false);
  InstallHandlerOnce();
  std::string temporary = Folder(path) + "/.ciscal-XXXXXX";
  int fd = -1;
  {
    const SignalsBlocked blocked;
    fd = mkstemp(temporary.data());
    if (fd < 0) Fail(path, "cannot create file", errno);
    staged_.push_back({temporary, path, false, Register(temporary, false)});
  }
  // mkstemp creates the file 0600; give it the mode a plain create would.
  fchmod(fd, 0666 & ~CurrentUmask());
  WriteAll(fd, content, path);
}

void OutputFiles::AddFolder(
    const std::string& path,
    const std::vector<std::pair<std::string, std::string>>& files) {
  RefuseSpecialTarget(path, /*folder=*/true);
  InstallHandlerOnce();
  std::string temporary = Folder(path) + "/.ciscal-XXXXXX";
  {
    const SignalsBlocked blocked;
    if (mkdtemp(temporary.data()) == nullptr) {
      Fail(path, "cannot create folder", errno);
    }
    staged_.push_back({temporary, path, true, Register(temporary, true)});
  }
  chmod(temporary.c_str(), 0777 & ~CurrentUmask());  // mkdtemp made it 0700
  for (const auto& [name, content] : files) {
    const std::string file = temporary + "/" + name;
    const int fd = open(file.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0666);
    if (fd < 0) Fail(path + "/" + name, "cannot create file", errno);
    WriteAll(fd, content, path + "/" + name);
  }
}

void OutputFiles::Commit() {
  // A folder where a file goes, or a file where a folder goes, would fail
  // its rename after others were in place: refuse before renaming any.
  for (const Staged& staged : staged_) {
    struct stat info;
    if (stat(staged.target.c_str(), &info) != 0) continue;
    if (!staged.folder && S_ISDIR(info.st_mode)) {
      Fail(staged.target, "cannot write file", EISDIR);
    }
    if (staged.folder && !S_ISDIR(info.st_mode)) {
      Fail(staged.target, "cannot write folder", ENOTDIR);
    }
  }
  // Should a rename still fail, the ones already made are removed: none of
  // the set is left, rather than a part of it.
  std::vector<std::string> renamed;
  const auto fail_and_remove_renamed = [&renamed](const std::string& target,
                                                  const char* what, int error) {
    for (const std::string& path : renamed) {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
    Fail(target, what, error);
  };
  for (Staged& staged : staged_) {
    struct stat info;
    if (staged.folder && stat(staged.target.c_str(), &info) == 0 &&
        S_ISDIR(info.st_mode)) {
      // rename() replaces only an empty folder: move the old one aside into
      // an empty temporary, then remove it.
      std::string old = Folder(staged.target) + "/.ciscal-XXXXXX";
      int slot = -1;
      {
        const SignalsBlocked blocked;
        if (mkdtemp(old.data()) == nullptr) {
          fail_and_remove_renamed(staged.target, "cannot replace folder",
                                  errno);
        }
        slot = Register(old, true);
      }
      if (std::rename(staged.target.c_str(), old.c_str()) != 0) {
        const int error = errno;
        rmdir(old.c_str());
        Unregister(slot);
        fail_and_remove_renamed(staged.target, "cannot replace folder", error);
      }
      std::error_code ignored;
      if (std::rename(staged.temporary.c_str(), staged.target.c_str()) != 0) {
        const int error = errno;
        std::rename(old.c_str(), staged.target.c_str());
        Unregister(slot);
        fail_and_remove_renamed(staged.target, "cannot write folder", error);
      }
      std::filesystem::remove_all(old, ignored);
      Unregister(slot);
    } else if (std::rename(staged.temporary.c_str(), staged.target.c_str()) !=
               0) {
      fail_and_remove_renamed(staged.target, "cannot write file", errno);
    }
    renamed.push_back(staged.target);
    Unregister(staged.slot);
    staged.slot = -1;
    staged.temporary.clear();
  }
  staged_.clear();
}

void WriteFileWhole(const std::string& path, const std::string& content) {
  OutputFiles out;
  out.Add(path, content);
  out.Commit();
}

void CreateFolders(const std::string& path) {
  std::string prefix;
  size_t begin = 0;
  while (begin <= path.size()) {
    size_t end = path.find('/', begin);
    if (end == std::string::npos) end = path.size();
    prefix = path.substr(0, end);
    begin = end + 1;
    if (prefix.empty() || prefix == "." || prefix == "..") continue;
    if (mkdir(prefix.c_str(), 0777) == 0) continue;
    const int error = errno;
    struct stat info;
    // Existing, or made by another process between our check and mkdir.
    if (stat(prefix.c_str(), &info) == 0 && S_ISDIR(info.st_mode)) continue;
    if (error == EEXIST) {
      throw InputError(PathForMessage(prefix) +
                       ": exists and is not a folder; expected an output "
                       "folder");
    }
    Fail(prefix, "cannot create folder", error);
  }
}

}  // namespace ciscal
