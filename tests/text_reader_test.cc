#include "core/text_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

using testing::HasSubstr;

// Reads an empivot-like file "N, F, NAME" and returns the error message, or
// "" when it parsed.
std::string ReadError(const std::string& content) {
  TempDir dir;
  const std::string path = dir.Write("x.txt", content);
  try {
    TextReader reader(path);
    const auto n = reader.ReadHeader(2, "N_G, N_frames, NAME");
    reader.ExpectPoints(n[0] * n[1], "N_G * N_frames");
    reader.ReadPoints(static_cast<int>(n[0] * n[1]), "G_j");
    reader.ExpectEnd("the last frame");
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(TextReader, AcceptsCrlfTabsAndSpaces) {
  EXPECT_EQ(ReadError("1, 2, x.txt\r\n1.0,\t2.0 , 3\r\n  4 5\t6\r\n"), "");
}

TEST(TextReader, AcceptsTrailingBlankLines) {
  EXPECT_EQ(ReadError("1, 1, x.txt\n1, 2, 3\n\n  \n"), "");
}

TEST(TextReader, ParsesValues) {
  TempDir dir;
  TextReader reader(dir.Write("x.txt", "2, 1, x\n1.5, -2, 3e2\n4,5,6\n"));
  reader.ReadHeader(2, "N, F, NAME");
  const PointCloud cloud = reader.ReadPoints(2, "p");
  EXPECT_EQ(cloud.point(0), Vec3(1.5, -2, 300));
  EXPECT_EQ(cloud.point(1), Vec3(4, 5, 6));
}

TEST(TextReader, MissingFile) {
  try {
    TextReader reader("/nonexistent/ciscal/file.txt");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/ciscal/file.txt"));
    EXPECT_THAT(e.what(), HasSubstr("cannot open"));
  }
}

TEST(TextReader, RejectsMalformedFilesNamingTheLine) {
  struct Case {
    std::string content;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"", "file is empty"},
      {"\n1,2,3\n", "x.txt:1: expected a header"},
      {"1, 2, x\n1,2,3\n", "only 1"},        // truncated
      {"1, 1, x\n1,2,3\n4,5,6\n", "has 2"},  // too many lines
      {"1, 1, x\n1,2,abc\n", "x.txt:2: expected a finite number"},
      {"1, 1, x\n1,2,nan\n", "x.txt:2: expected a finite number"},
      {"1, 1, x\n1,inf,2\n", "x.txt:2: expected a finite number"},
      {"1, 1, x\n1,2\n", "x.txt:2: expected 3 numbers"},
      {"1, 1, x\n1,2,3,4\n", "x.txt:2: expected 3 numbers"},
      {"-1, 1, x\n", "x.txt:1: header field 1"},
      {"1000000000000, 1, x\n", "must be between 1 and"},
      {"a, 1, x\n", "must be a whole number"},
      {"1, x\n", "header field 2"},
      {std::string("1, 1, x\n1,2,\0", 13), "binary data"},
      {"1, 1, x\n1e999,2,3\n", "expected a finite number"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.content);
    EXPECT_THAT(ReadError(c.content), HasSubstr(c.message));
  }
}

TEST(TextReader, HugeCountFailsFastWithoutAllocating) {
  // 10^7 markers times 10^7 frames would be petabytes; the line count check
  // refuses it before any allocation.
  EXPECT_THAT(ReadError("10000000, 10000000, x\n1,2,3\n"), HasSubstr("only 1"));
}

TEST(TextReader, AcceptsCrOnlyLineEndsAndAByteOrderMark) {
  EXPECT_EQ(ReadError("1, 2, x.txt\r1,2,3\r4,5,6\r"), "");
  EXPECT_EQ(ReadError("\xEF\xBB\xBF"
                      "1, 1, x.txt\n1,2,3\n"),
            "");
}

TEST(TextReader, LineNumbersCountEveryKindOfLineEnd) {
  // Lines 1-4 end in LF, CRLF, CR and blank: the bad point is on line 5.
  EXPECT_THAT(ReadError("1, 2, x\n1,2,3\r\n\r\n\n1,2,x\n"),
              HasSubstr("x.txt:5: expected a finite number"));
}

TEST(TextReader, UnderflowReadsAsZeroOverflowIsRefused) {
  double value = 1.0;
  EXPECT_TRUE(ParseFiniteDouble("1e-400", &value));
  EXPECT_EQ(value, 0.0);
  EXPECT_FALSE(ParseFiniteDouble("1e400", &value));
  EXPECT_FALSE(ParseFiniteDouble("0x", &value));
  EXPECT_FALSE(ParseFiniteDouble("", &value));
}

TEST(TextReader, ParsesUnsignedIntegersStrictly) {
  uint64_t value = 0;
  EXPECT_TRUE(ParseUnsignedInteger("18446744073709551615", &value));
  EXPECT_EQ(value, 18446744073709551615u);
  EXPECT_TRUE(ParseUnsignedInteger("007", &value));
  EXPECT_EQ(value, 7u);
  for (const char* bad : {"", "-1", "+1", " 1", "1 ", "1.0", "1e3", "0x10",
                          "18446744073709551616"}) {
    EXPECT_FALSE(ParseUnsignedInteger(bad, &value)) << bad;
  }
}

TEST(TextReader, QuotesMessagesOnOnePrintableLine) {
  EXPECT_EQ(QuoteForMessage("  a\tb\x01\xff  "), "\"a\\x09b\\x01\\xFF\"");
  EXPECT_EQ(QuoteForMessage(std::string(100, 'z'), 5), "\"zzzzz...\"");
}

TEST(TextReader, FolderIsRefused) {
  TempDir dir;
  try {
    TextReader reader(dir.path());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("is a folder, expected a data file"));
  }
}

TEST(TextReader, SplitAndTrim) {
  EXPECT_EQ(SplitAndTrim(" a ,b,\t c\r", ','),
            (std::vector<std::string>{"a", "b", "c"}));
}

}  // namespace
}  // namespace ciscal
