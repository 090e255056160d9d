#include "apps/app_main.h"

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "ciscal/core/error.h"
#include "ciscal/core/text_reader.h"

DECLARE_bool(help);
DECLARE_bool(helpshort);

namespace ciscal {
namespace {

// The program's own flags are defined in the project's source tree; glog's
// and gflags' own in their libraries' sources.
bool IsOwnFlag(const gflags::CommandLineFlagInfo& flag) {
  return flag.filename.rfind(CISCAL_SOURCE_DIR "/", 0) == 0;
}

// --help: the usage and the program's own flags; --helpfull has the rest.
void PrintShortHelp(const char* program) {
  std::cout << program << ": " << gflags::ProgramUsage() << "\n\nFlags:\n";
  std::vector<gflags::CommandLineFlagInfo> flags;
  gflags::GetAllFlags(&flags);
  for (const gflags::CommandLineFlagInfo& flag : flags) {
    if (IsOwnFlag(flag)) std::cout << gflags::DescribeOneFlag(flag);
  }
  std::cout << "\n--helpfull lists every flag (logging included), --version "
               "prints the version.\n";
}

}  // namespace

int AppMain(int argc, char** argv, const std::string& usage,
            const std::function<int(const std::vector<std::string>&)>& body) {
  gflags::SetUsageMessage(usage);
  gflags::SetVersionString(CISCAL_VERSION);
  gflags::ParseCommandLineNonHelpFlags(&argc, &argv, /*remove_flags=*/true);
  if (FLAGS_help || FLAGS_helpshort) {
    PrintShortHelp(gflags::ProgramInvocationShortName());
    return 0;
  }
  gflags::HandleCommandLineHelpFlags();  // --helpfull, --version, ...
  FLAGS_logtostderr = true;
  google::InitGoogleLogging(argv[0]);
  const std::vector<std::string> args(argv + 1, argv + argc);
  return RunReportingInputErrors([&] { return body(args); });
}

int RunReportingInputErrors(const std::function<int()>& body) {
  int status = 1;
  try {
    status = body();
  } catch (const InputError& error) {
    std::cerr << "error: " << error.what() << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "error: out of memory; the input is too large for this "
                 "machine (use fewer frames)\n";
    return 1;
  } catch (const std::filesystem::filesystem_error& error) {
    std::cerr << "error: " << PathForMessage(error.path1().string()) << ": "
              << error.code().message() << "\n";
    return 1;
  }
  // A full disk or a closed pipe shows only when the buffered output is
  // flushed: a report cut short must not exit 0 (`> /dev/full` used to).
  std::cout.flush();
  errno = 0;
  if (!std::cout.good() || std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::cerr << "error: cannot write the standard output"
              << (errno != 0 ? std::string(": ") + std::strerror(errno) : "")
              << "\n";
    return 1;
  }
  return status;
}

}  // namespace ciscal
