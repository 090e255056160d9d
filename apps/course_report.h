#ifndef CISCAL_APPS_COURSE_REPORT_H_
#define CISCAL_APPS_COURSE_REPORT_H_

#include <string>

#include "ciscal/core/pa1_io.h"

namespace ciscal {

// Pieces shared by the apps of the course's assignments (pa1_app, pa2_app).

// Exists at all: an optional file that exists but cannot be read is an error.
bool FileExists(const std::string& path);

// Prints the errors of `ours` against the course's expected output1: both
// posts and C_expected (max and RMS).
void PrintOutput1Comparison(const Output1& ours, const Output1& expected);

}  // namespace ciscal

#endif  // CISCAL_APPS_COURSE_REPORT_H_
