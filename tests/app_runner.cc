#include "tests/app_runner.h"

#include <sys/wait.h>

#include <cstdlib>

#include "tests/test_support.h"

namespace ciscal {

RunResult RunCommand(const std::string& command) {
  TempDir dir;
  const std::string out = dir.path() + "/out", err = dir.path() + "/err";
  const int status = std::system(
      ("(" + command + ") > '" + out + "' 2> '" + err + "'").c_str());
  RunResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.stdout_text = ReadFileToString(out);
  result.output = result.stdout_text + ReadFileToString(err);
  return result;
}

}  // namespace ciscal
