#ifndef CISCAL_APPS_APP_MAIN_H_
#define CISCAL_APPS_APP_MAIN_H_

#include <functional>
#include <string>
#include <vector>

namespace ciscal {

// Shared entry point of the command-line programs: parses gflags (with
// `usage` as the --help text), starts glog logging to stderr, runs `body`
// with the positional arguments, and turns an InputError into a one-line
// "error: ..." message and exit status 1.
int AppMain(int argc, char** argv, const std::string& usage,
            const std::function<int(const std::vector<std::string>&)>& body);

// AppMain for a program that takes flags only: a positional argument is an
// error.
int AppMainFlagsOnly(int argc, char** argv, const std::string& usage,
                     const std::function<int()>& body);

// The error handling of AppMain alone, for programs that parse their own
// command line (speed_bench, through Google Benchmark): runs `body`, and
// turns an InputError into "error: ..." on stderr and exit status 1.
int RunReportingInputErrors(const std::function<int()>& body);

// Throws InputError "--NAME must be between LO and HI, got VALUE" unless
// lo <= value <= hi (NaN is outside every range): the check every numeric
// flag gets before it reaches the library.
void CheckFlagRange(const std::string& name, double value, double lo,
                    double hi);

// `text` kept for the program's life: gflags keeps a flag's help text by
// pointer, and a help text built from a library table is made at start-up.
const char* HelpText(const std::string& text);

}  // namespace ciscal

#endif  // CISCAL_APPS_APP_MAIN_H_
