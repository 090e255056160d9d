#ifndef CISCAL_TESTS_APP_RUNNER_H_
#define CISCAL_TESTS_APP_RUNNER_H_

#include <string>

namespace ciscal {

// A command-line program run as a user runs it, through the shell.
struct RunResult {
  int exit_code;       // -1 when it did not exit normally (a signal)
  std::string output;  // stdout and stderr together
  std::string stdout_text;
};

RunResult RunCommand(const std::string& command);

}  // namespace ciscal

#endif  // CISCAL_TESTS_APP_RUNNER_H_
