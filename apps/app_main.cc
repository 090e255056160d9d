#include "apps/app_main.h"

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "core/error.h"
#include "core/text_reader.h"

namespace ciscal {

int AppMain(int argc, char** argv, const std::string& usage,
            const std::function<int(const std::vector<std::string>&)>& body) {
  gflags::SetUsageMessage(usage);
  gflags::ParseCommandLineFlags(&argc, &argv, /*remove_flags=*/true);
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
