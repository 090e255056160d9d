// libFuzzer target for the whole PA1 computation (ReadPa1Input + RunPa1):
// the first byte picks which of data/synth-a's four input files the rest of
// the input replaces. Every input must be refused with InputError or give
// finite posts, tips and C_expected: a NaN or Inf written as a result is a
// finding, as is a crash or a sanitizer report.

#include <glog/logging.h>

#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "ciscal/core/error.h"
#include "ciscal/pa1/pa1_pipeline.h"
#include "fuzz/work_dir.h"

namespace {

const char* const kKinds[] = {"calbody", "calreadings", "empivot", "optpivot"};

std::string Slurp(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  CHECK(file) << "cannot open " << path;
  return std::string(std::istreambuf_iterator<char>(file), {});
}

void Spit(const std::string& path, const char* data, size_t size) {
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(data, size);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ciscal;
  if (size == 0) return 0;
  static const WorkDir dir;
  static const std::string root = dir.path() + "/s";
  static const std::vector<std::string> good = [] {
    std::vector<std::string> texts;
    for (const char* kind : kKinds) {
      texts.push_back(Slurp(std::string(CISCAL_SOURCE_DIR) + "/data/synth-a-" +
                            kind + ".txt"));
    }
    return texts;
  }();
  const size_t which = data[0] % 4;
  for (size_t k = 0; k < 4; ++k) {
    const std::string path = root + "-" + kKinds[k] + ".txt";
    if (k == which) {
      Spit(path, reinterpret_cast<const char*>(data) + 1, size - 1);
    } else {
      Spit(path, good[k].data(), good[k].size());
    }
  }
  try {
    const Pa1Result result = RunPa1(ReadPa1Input(root));
    CHECK(result.output.em_post.allFinite() &&
          result.output.opt_post.allFinite() &&
          result.em_pivot.tip.allFinite() && result.opt_pivot.tip.allFinite())
        << "non-finite post or tip";
    for (const PointCloud& frame : result.output.c_expected) {
      CHECK(frame.points().allFinite()) << "non-finite C_expected";
    }
  } catch (const InputError&) {
    // Refused with a message: the expected answer to a bad data set.
  }
  return 0;
}
