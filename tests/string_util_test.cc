#include "ciscal/core/string_util.h"

#include <gtest/gtest.h>

namespace ciscal {
namespace {

TEST(StringUtil, PrintfFormatsAnyLength) {
  EXPECT_EQ(StringPrintf("%.2f mm, %d frames", 1.234, 12),
            "1.23 mm, 12 frames");
  EXPECT_EQ(StringPrintf("%s", ""), "");
  const std::string long_text(1000, 'x');
  EXPECT_EQ(StringPrintf("<%s>", long_text.c_str()), "<" + long_text + ">");
}

TEST(StringUtil, JoinPutsTheSeparatorBetweenParts) {
  EXPECT_EQ(Join({}), "");
  EXPECT_EQ(Join({"a"}), "a");
  EXPECT_EQ(Join({"a", "b", "c"}), "a, b, c");
  EXPECT_EQ(Join({"a", "", "c"}, "\n"), "a\n\nc");
}

}  // namespace
}  // namespace ciscal
