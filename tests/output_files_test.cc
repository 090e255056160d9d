#include "ciscal/core/output_files.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "ciscal/core/error.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

using testing::HasSubstr;

std::vector<std::string> Entries(const std::string& folder) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

// A device, a FIFO or a symbolic link at the target is never replaced by the
// written file (a rename over /dev/full used to turn it into a file).
TEST(OutputFiles, RefusesToReplaceADeviceAFifoOrALink) {
  TempDir dir;
  const std::string fifo = dir.path() + "/fifo.json";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const std::string elsewhere = dir.Write("elsewhere.txt", "not ours\n");
  const std::string link = dir.path() + "/link.json";
  std::filesystem::create_symlink(elsewhere, link);
  std::vector<std::string> targets = {fifo, link};
  const std::string device = dir.path() + "/null.json";
  // Only root may make a device node (CI runs as root).
  if (mknod(device.c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0) {
    targets.push_back(device);
  }
  for (const std::string& target : targets) {
    EXPECT_THAT(
        [&] { WriteFileWhole(target, "x"); },
        testing::ThrowsMessage<InputError>(HasSubstr("refusing to replace it")))
        << target;
    EXPECT_FALSE(std::filesystem::is_regular_file(
        std::filesystem::symlink_status(target)))
        << target;
  }
  EXPECT_TRUE(std::filesystem::is_symlink(link));
  EXPECT_EQ(ReadFileToString(elsewhere), "not ours\n");
  EXPECT_TRUE(std::filesystem::is_fifo(fifo));
  OutputFiles folder;
  EXPECT_THROW(folder.AddFolder(link, {{"a.txt", "a"}}), InputError);
  // Nothing left behind but what was there.
  EXPECT_EQ(Entries(dir.path()).size(), targets.size() + 1);
}

TEST(OutputFiles, NothingIsVisibleBeforeCommit) {
  TempDir dir;
  {
    OutputFiles out;
    out.Add(dir.path() + "/a.txt", "a");
    out.AddFolder(dir.path() + "/m", {{"0.txt", "zero"}, {"1.txt", "one"}});
    EXPECT_FALSE(PathExists(dir.path() + "/a.txt"));
    EXPECT_FALSE(PathExists(dir.path() + "/m"));
    out.Commit();
  }
  EXPECT_EQ(ReadFileToString(dir.path() + "/a.txt"), "a");
  EXPECT_EQ(ReadFileToString(dir.path() + "/m/1.txt"), "one");
  EXPECT_EQ(Entries(dir.path()), (std::vector<std::string>{"a.txt", "m"}));
  // A second run replaces the folder's contents whole.
  OutputFiles again;
  again.AddFolder(dir.path() + "/m", {{"2.txt", "two"}});
  again.Commit();
  EXPECT_EQ(Entries(dir.path() + "/m"), (std::vector<std::string>{"2.txt"}));
  EXPECT_EQ(Entries(dir.path()), (std::vector<std::string>{"a.txt", "m"}));
}

TEST(OutputFiles, AFailureLeavesNoneOfTheSet) {
  TempDir dir;
  try {
    OutputFiles out;
    out.Add(dir.path() + "/first.txt", "1");
    out.AddFolder(dir.path() + "/folder", {{"x.txt", "x"}});
    out.Add(dir.path() + "/missing/second.txt", "2");  // no such folder
    out.Commit();
    FAIL() << "wrote into a missing folder";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("missing/second.txt: cannot create file"));
  }
  EXPECT_TRUE(Entries(dir.path()).empty());
}

// Something in the way of a later target is found before
// the first rename, so no part of the set appears.
TEST(OutputFiles, SomethingInTheWayLeavesNoneOfTheSet) {
  TempDir dir;
  std::filesystem::create_directory(dir.path() + "/b.txt");
  dir.Write("m", "a file where a folder goes");
  for (const bool folder_in_the_way : {true, false}) {
    SCOPED_TRACE(folder_in_the_way);
    OutputFiles out;
    out.Add(dir.path() + "/a.txt", "a");
    if (folder_in_the_way) {
      out.Add(dir.path() + "/b.txt", "b");
    } else {
      out.AddFolder(dir.path() + "/m", {{"0.txt", "zero"}});
    }
    EXPECT_THROW(out.Commit(), InputError);
  }
  EXPECT_EQ(Entries(dir.path()), (std::vector<std::string>{"b.txt", "m"}));
  EXPECT_EQ(ReadFileToString(dir.path() + "/m"), "a file where a folder goes");
}

TEST(OutputFiles, ATargetNameOf255BytesWorks) {
  TempDir dir;
  // The temporary's name is short whatever the target's (it was the target's
  // name plus ".tmp.XXXXXX", beyond NAME_MAX for a 245-byte name).
  const std::string name(255, 'n');
  WriteFileWhole(dir.path() + "/" + name, "long");
  EXPECT_EQ(ReadFileToString(dir.path() + "/" + name), "long");
  EXPECT_EQ(Entries(dir.path()).size(), 1u);
}

// A signal between writing and renaming removes the temporaries, then ends
// the process with that signal.
TEST(OutputFiles, ASignalBeforeCommitLeavesNoTemporary) {
  for (const int signal_number : {SIGINT, SIGTERM, SIGHUP}) {
    TempDir dir;
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      OutputFiles out;
      out.Add(dir.path() + "/a.txt", std::string(1 << 20, 'a'));
      out.AddFolder(dir.path() + "/m", {{"0.txt", "0"}, {"1.txt", "1"}});
      raise(signal_number);
      _exit(0);  // not reached
    }
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status));
    EXPECT_EQ(WTERMSIG(status), signal_number);
    EXPECT_TRUE(Entries(dir.path()).empty())
        << "left " << Entries(dir.path()).front();
  }
}

TEST(OutputFiles, ConcurrentRunsCreatingTheSameFolderBothSucceed) {
  for (int round = 0; round < 5; ++round) {
    TempDir dir;
    const std::string folder = dir.path() + "/a/b/c/d/e/f";
    std::vector<pid_t> children;
    for (int i = 0; i < 8; ++i) {
      const pid_t child = fork();
      ASSERT_GE(child, 0);
      if (child == 0) {
        try {
          CreateFolders(folder);
          _exit(0);
        } catch (const InputError&) {
          _exit(1);
        }
      }
      children.push_back(child);
    }
    for (const pid_t child : children) {
      int status = 0;
      ASSERT_EQ(waitpid(child, &status, 0), child);
      EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    }
    EXPECT_TRUE(std::filesystem::is_directory(folder));
  }
}

TEST(OutputFiles, AFileInTheWayOfAFolderIsAnError) {
  TempDir dir;
  const std::string file = dir.Write("plain", "x");
  EXPECT_NO_THROW(CreateFolders(dir.path()));
  EXPECT_THAT([&] { CreateFolders(file + "/sub"); },
              testing::ThrowsMessage<InputError>(
                  HasSubstr("exists and is not a folder")));
}

}  // namespace
}  // namespace ciscal
