#include "apps/app_main.h"

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <iostream>

#include "ciscal/core/error.h"
#include "ciscal/core/string_util.h"
#include "ciscal/core/text_reader.h"

DECLARE_bool(help);
DECLARE_bool(helpshort);

namespace ciscal {
namespace {

// The program's own flags are defined in the project's apps/ and bench/;
// glog's and gflags' own in their libraries' sources (./src/logging.cc,
// /build/gflags-.../src/gflags.cc). The file name is the compiler's: absolute
// in a plain build, relative (../../apps/x.cc) when ccache's base_dir
// rewrites the paths.
bool IsOwnFlag(const gflags::CommandLineFlagInfo& flag) {
  std::string path = flag.filename;
  if (path.rfind(CISCAL_SOURCE_DIR "/", 0) == 0) return true;
  if (path.empty() || path[0] == '/') return false;
  while (path.rfind("./", 0) == 0 || path.rfind("../", 0) == 0) {
    path.erase(0, path.find('/') + 1);
  }
  return path.rfind("apps/", 0) == 0 || path.rfind("bench/", 0) == 0;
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

int AppMainFlagsOnly(int argc, char** argv, const std::string& usage,
                     const std::function<int()>& body) {
  return AppMain(argc, argv, usage, [&](const std::vector<std::string>& args) {
    if (!args.empty()) {
      throw InputError("unexpected argument \"" + args[0] + "\" (see --help)");
    }
    return body();
  });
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

void CheckFlagRange(const std::string& name, double value, double lo,
                    double hi) {
  if (value >= lo && value <= hi) return;
  throw InputError(StringPrintf("--%s must be between %.10g and %.10g, got %g",
                                name.c_str(), lo, hi, value));
}

const char* HelpText(const std::string& text) {
  static std::deque<std::string>* texts = new std::deque<std::string>;
  return texts->emplace_back(text).c_str();
}

}  // namespace ciscal
