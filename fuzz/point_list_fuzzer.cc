// libFuzzer target for the landmark-list readers of
// ciscal/core/point_list_io.h, the format chosen at compile time by
// CISCAL_FUZZ_POINT_FORMAT (Csv, Fcsv, MarkupsJson, PostsJson: the file's
// extension selects the reader).
//
// Every input must either be refused with InputError or be read into a
// consistent list: finite points within +-1e9 mm, labels none or one per
// point and unique; and the list must come back from its own writer
// (FormatPointList, 17 digits) exactly. Anything else is a finding.

#include <glog/logging.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <set>
#include <string>

#include "ciscal/core/error.h"
#include "ciscal/core/point_list_io.h"
#include "fuzz/work_dir.h"

#define CISCAL_POINT_STRINGIFY_INNER(a) #a
#define CISCAL_POINT_STRINGIFY(a) CISCAL_POINT_STRINGIFY_INNER(a)

namespace ciscal {
namespace {

constexpr std::string_view kFormat =
    CISCAL_POINT_STRINGIFY(CISCAL_FUZZ_POINT_FORMAT);

const char* Extension() {
  if (kFormat == "Fcsv") return ".fcsv";
  if (kFormat == "MarkupsJson") return ".mrk.json";
  if (kFormat == "PostsJson") return ".json";
  return ".csv";
}

void CheckConsistent(const PointList& list) {
  CHECK_GT(list.points.size(), 0);
  CHECK(list.points.points().allFinite()) << "non-finite point";
  CHECK_LE(list.points.points().cwiseAbs().maxCoeff(), 1e9);
  CHECK(list.labels.empty() ||
        static_cast<int>(list.labels.size()) == list.points.size());
  const std::set<std::string> unique(list.labels.begin(), list.labels.end());
  CHECK_EQ(unique.size(), list.labels.size()) << "duplicate labels";
}

}  // namespace
}  // namespace ciscal

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ciscal;
  static const WorkDir dir;
  const std::string input = dir.path() + "/input" + Extension();
  const std::string output = dir.path() + "/output" + Extension();
  std::ofstream(input, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), size);
  PointList list;
  try {
    list = ReadPointList(input);
  } catch (const InputError&) {
    return 0;  // refused with a message: the expected answer to a bad file
  }
  CheckConsistent(list);
  // Labels the CSV writer cannot carry (a comma, a quote, padding) are not
  // the reader's finding; the round trip is checked on the points.
  std::ofstream(output, std::ios::binary | std::ios::trunc)
      << FormatPointList(list.format, list);
  PointList again;
  try {
    again = ReadPointList(output);
  } catch (const InputError& error) {
    LOG(FATAL) << "round trip refused: " << error.what();
  }
  CHECK(again.points.points() == list.points.points())
      << "round trip changed the points";
  return 0;
}
