#include "ciscal/core/text_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>

#include "ciscal/core/error.h"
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

// ---- Hardening ------------------------------------------------------------

TEST(TextReader, RefusesNumbersTheFormatsDoNotDefine) {
  // strtod takes all of these; a hex float in a calbody moved a post 3 mm.
  for (const char* token :
       {"0x1p3",  "0X10", "0x.8",  "inf", "-infinity", "INF", "nan",
        "nan(1)", " 1",   "1 ",    "1e",  "1e+",       ".",   "+",
        "-",      "e5",   "1.2.3", "1,5", "--1",       "1d0"}) {
    double value = 0.0;
    EXPECT_FALSE(ParseFiniteDouble(token, &value)) << token;
  }
  for (const auto& [token, expected] :
       std::vector<std::pair<const char*, double>>{{"8", 8.0},
                                                   {"+8", 8.0},
                                                   {"-0.5", -0.5},
                                                   {".5", 0.5},
                                                   {"5.", 5.0},
                                                   {"1e3", 1000.0},
                                                   {"1.5E-2", 0.015},
                                                   {"-2e+1", -20.0},
                                                   {"007", 7.0}}) {
    double value = 0.0;
    EXPECT_TRUE(ParseFiniteDouble(token, &value)) << token;
    EXPECT_EQ(value, expected) << token;
  }
  EXPECT_THAT(ReadError("1, 1, x\n0x1p3, 2, 3\n"),
              HasSubstr("x.txt:2: expected a finite number"));
}

TEST(TextReader, RefusesAFifoAtOnceInsteadOfBlocking) {
  TempDir dir;
  const std::string fifo = dir.path() + "/pipe-calbody.txt";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  // Without the check, open() waits for a writer that never comes.
  try {
    TextReader reader(fifo);
    FAIL() << "read a FIFO";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("is not a regular file (a FIFO)"));
  }
  try {
    TextReader reader("/dev/null");
    FAIL() << "read /dev/null";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("a character device"));
  }
}

TEST(TextReader, PathsInMessagesAreEscaped) {
  TempDir dir;
  const std::string name = "evil\n\x1b[31mred\xff.txt";
  const std::string path = dir.Write(name, "1, 1, x\n1,2,x\n");
  for (const std::string& file : {path, dir.path() + "/missing\n\x1b[2J"}) {
    try {
      TextReader reader(file);
      reader.ReadHeader(2, "N_G, N_frames, NAME");
      reader.ExpectPoints(1, "G_j");
      reader.ReadPoints(1, "G_j");
      FAIL() << "no error";
    } catch (const InputError& e) {
      const std::string message = e.what();
      for (const char c : message) {
        const unsigned char byte = c;
        EXPECT_TRUE(byte >= 0x20 && byte < 0x7f)
            << "raw byte " << int{byte} << " in " << QuoteForMessage(message);
      }
      EXPECT_THAT(message, HasSubstr("\\x0A"));
      EXPECT_THAT(message, HasSubstr("\\x1B"));
    }
  }
  EXPECT_EQ(PathForMessage("plain/path name.txt"), "plain/path name.txt");
  EXPECT_EQ(PathForMessage("a\tb"), "\"a\\x09b\"");
}

TEST(TextReader, CountsTheFieldsOfALongLineWithoutSplittingIt) {
  std::string line = "1, 1, x\n";
  for (int i = 0; i < 100000; ++i) line += "1 ";
  line += "\n";
  EXPECT_THAT(ReadError(line), HasSubstr("found 100000 fields"));
  std::string commas = "1, 1, x\n1";
  for (int i = 0; i < 100000; ++i) commas += ",1";
  EXPECT_THAT(ReadError(commas + "\n"), HasSubstr("found 100001 fields"));
  std::string header = "1";
  for (int i = 0; i < 100000; ++i) header += ",1";
  EXPECT_THAT(ReadError(header + "\n1,2,3\n"), HasSubstr("expected a header"));
}

// AddressSanitizer reserves terabytes of address space: no limit possible.
#if defined(__SANITIZE_ADDRESS__)
#define CISCAL_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CISCAL_ASAN 1
#endif
#endif

#ifndef CISCAL_ASAN
// One line of 256 MiB (the largest file a reader takes) of "1 1 1 ...": split
// into strings it took 5 GB. Read in a child limited to 1.5 GB of address
// space, which holds the file, one copy of the line and the program.
TEST(TextReader, ALineOf256MiBIsRefusedInBoundedMemory) {
  TempDir dir;
  const std::string path = dir.path() + "/long-empivot.txt";
  {
    std::ofstream file(path, std::ios::binary);
    file << "1, 1, x\n";
    const std::string chunk(1 << 20, ' ');
    std::string ones = chunk;
    for (size_t i = 0; i < ones.size(); i += 2) ones[i] = '1';
    const long long body = TextReader::kMaxFileBytes - 16;
    for (long long written = 0; written + (1 << 20) <= body;
         written += 1 << 20) {
      file << ones;
    }
    file << "\n";
  }
  std::fflush(nullptr);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const rlimit limit = {1500LL << 20, 1500LL << 20};
    setrlimit(RLIMIT_AS, &limit);
    int code = 3;
    try {
      TextReader reader(path);
      const auto n = reader.ReadHeader(2, "N_G, N_frames, NAME");
      reader.ExpectPoints(n[0] * n[1], "G_j");
      reader.ReadPoints(1, "G_j");
      code = 2;  // accepted: wrong
    } catch (const InputError& e) {
      code =
          std::string(e.what()).find("expected 3 numbers") != std::string::npos
              ? 0
              : 4;
    } catch (const std::bad_alloc&) {
      code = 5;
    }
    _exit(code);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by a signal";
  EXPECT_EQ(WEXITSTATUS(status), 0)
      << "2: accepted, 4: another message, 5: out of memory";
}
#endif

}  // namespace
}  // namespace ciscal
