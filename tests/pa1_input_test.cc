#include "ciscal/pa1/pa1_input.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ciscal/core/error.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

using testing::HasSubstr;

// The headers' counts are compared before any file is
// parsed. Here the calreadings' N_D disagrees with the calbody's and the
// empivot's body is broken; the mismatch is what must be reported (before,
// every file was parsed first, so the empivot's error came first, and a
// mismatch in a large set cost the parse of every file).
TEST(Pa1Input, HeadersAreComparedBeforeAnyFileIsParsed) {
  TempDir dir;
  const std::string root = dir.path() + "/set";
  dir.Write("set-calbody.txt",
            "1, 1, 1, set-calbody.txt\n0,0,0\n1,1,1\n2,2,2\n");
  dir.Write("set-calreadings.txt",
            "2, 1, 1, 1, set-calreadings.txt\n0,0,0\n0,0,1\n1,1,1\n2,2,2\n");
  dir.Write("set-empivot.txt", "3, 1, set-empivot.txt\n0,0,0\nbroken\n");
  dir.Write("set-optpivot.txt",
            "1, 3, 1, set-optpivot.txt\n0,0,0\n1,0,0\n0,1,0\n0,0,1\n");
  EXPECT_THAT([&] { ReadPa1Input(root); },
              testing::ThrowsMessage<InputError>(HasSubstr(
                  "set-calreadings.txt:1: inconsistent data set: N_D is 2 but "
                  "the calbody's is 1")));
  // The optpivot's N_D too.
  dir.Write("set-calreadings.txt",
            "1, 1, 1, 1, set-calreadings.txt\n0,0,0\n1,1,1\n2,2,2\n");
  dir.Write("set-optpivot.txt",
            "2, 3, 1, set-optpivot.txt\n0,0,0\n0,0,0\n1,0,0\n0,1,0\n0,0,1\n");
  EXPECT_THAT([&] { ReadPa1Input(root); },
              testing::ThrowsMessage<InputError>(
                  HasSubstr("set-optpivot.txt:1: inconsistent data set")));
}

}  // namespace
}  // namespace ciscal
