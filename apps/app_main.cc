#include "apps/app_main.h"

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <iostream>

#include "core/error.h"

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
  try {
    return body();
  } catch (const InputError& error) {
    std::cerr << "error: " << error.what() << "\n";
    return 1;
  }
}

}  // namespace ciscal
