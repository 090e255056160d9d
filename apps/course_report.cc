#include "apps/course_report.h"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "ciscal/core/error.h"
#include "ciscal/core/text_reader.h"

namespace ciscal {

bool FileExists(const std::string& path) {
  struct stat info;
  return stat(path.c_str(), &info) == 0;
}

void PrintOutput1Comparison(const Output1& ours, const Output1& expected) {
  std::printf("Against %s:\n", "the expected output1");
  std::printf("  EM post       error %.4f mm\n",
              (ours.em_post - expected.em_post).norm());
  std::printf("  optical post  error %.4f mm\n",
              (ours.opt_post - expected.opt_post).norm());
  if (ours.c_expected.size() != expected.c_expected.size() ||
      ours.c_expected[0].size() != expected.c_expected[0].size()) {
    std::printf("  C_expected    sizes differ, not compared\n");
    return;
  }
  double max_error = 0.0, sum_squares = 0.0;
  int count = 0;
  for (size_t k = 0; k < ours.c_expected.size(); ++k) {
    const PointErrors e = ComparePoints(ours.c_expected[k].points(),
                                        expected.c_expected[k].points());
    max_error = std::max(max_error, e.max);
    sum_squares += e.rms * e.rms * ours.c_expected[k].size();
    count += ours.c_expected[k].size();
  }
  std::printf("  C_expected    max %.4f mm, RMS %.4f mm over %d points\n",
              max_error, std::sqrt(sum_squares / count), count);
}

void CheckNotACourseFile(const std::string& out_path, const std::string& root) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::path out = fs::weakly_canonical(out_path, error);
  if (error) return;
  for (const char* kind :
       {"calbody", "calreadings", "empivot", "optpivot", "output1",
        "auxilliary1", "ct-fiducials", "em-fiducialss", "EM-nav", "output2",
        "auxilliary2"}) {
    const std::string input = root + "-" + kind + ".txt";
    const fs::path in = fs::weakly_canonical(input, error);
    if (!error && in == out) {
      throw InputError(PathForMessage(out_path) +
                       ": writing the output there "
                       "would overwrite the data set's " +
                       kind + " file " + PathForMessage(input) +
                       " (the reference it is compared against); choose "
                       "another --output_dir");
    }
  }
}

}  // namespace ciscal
