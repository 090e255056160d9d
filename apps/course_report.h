#ifndef CISCAL_APPS_COURSE_REPORT_H_
#define CISCAL_APPS_COURSE_REPORT_H_

#include <string>

#include "ciscal/core/pa1_io.h"

namespace ciscal {

// Pieces shared by the apps of the course's assignments (pa1_app, pa2_app).

// Exists at all: an optional file that exists but cannot be read is an error.
bool FileExists(const std::string& path);

// The output must never replace one of the data set's own files (PA1's and
// PA2's inputs and references): with --output_dir=<the set's folder> it
// would replace the course's expected output1, and the next run would
// compare against itself. Throws InputError naming both.
void CheckNotACourseFile(const std::string& out_path, const std::string& root);

// Prints the errors of `ours` against the course's expected output1: both
// posts and C_expected (max and RMS).
void PrintOutput1Comparison(const Output1& ours, const Output1& expected);

}  // namespace ciscal

#endif  // CISCAL_APPS_COURSE_REPORT_H_
