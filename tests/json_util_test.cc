#include "ciscal/core/json_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>

namespace ciscal {
namespace {

TEST(JsonUtil, StringsStayValidUtf8WhateverTheBytes) {
  EXPECT_EQ(JsonString("plain"), "\"plain\"");
  EXPECT_EQ(JsonString("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(JsonString("line\nfeed\t\x1b"),
            "\"line\\u000Afeed\\u0009\\u001B\"");
  // Valid UTF-8 is kept: e acute, a CJK character, an emoji.
  EXPECT_EQ(JsonString("caf\xC3\xA9 \xE6\x97\xA5 \xF0\x9F\x98\x80"),
            "\"caf\xC3\xA9 \xE6\x97\xA5 \xF0\x9F\x98\x80\"");
  // Latin-1, a lone continuation byte, an overlong '/', a UTF-16 surrogate,
  // a code point above U+10FFFF, a truncated sequence: each byte as \xNN.
  EXPECT_EQ(JsonString("caf\xE9"), "\"caf\\\\xE9\"");
  EXPECT_EQ(JsonString("\x80"), "\"\\\\x80\"");
  EXPECT_EQ(JsonString("\xC0\xAF"), "\"\\\\xC0\\\\xAF\"");
  EXPECT_EQ(JsonString("\xED\xA0\x80"), "\"\\\\xED\\\\xA0\\\\x80\"");
  EXPECT_EQ(JsonString("\xF4\x90\x80\x80"), "\"\\\\xF4\\\\x90\\\\x80\\\\x80\"");
  EXPECT_EQ(JsonString("\xE6\x97"), "\"\\\\xE6\\\\x97\"");
  EXPECT_EQ(JsonString(std::string("nul\0byte", 8)), "\"nul\\u0000byte\"");
}

TEST(JsonUtil, NumbersKeepFullPrecision) {
  EXPECT_EQ(JsonNumber(0.1), "0.1");
  EXPECT_EQ(JsonNumber(1.0), "1");
  EXPECT_EQ(JsonNumber(-86.56978815123456), "-86.56978815123456");
  EXPECT_EQ(JsonNumber(std::nan("")), "null");
  EXPECT_EQ(JsonNumber(HUGE_VAL), "null");
  // Read back exactly, including the extremes.
  for (double value :
       {1.0 / 3.0, M_PI * 1e200, 5e-324, -2.2250738585072014e-308,
        199.11018131231313, std::numeric_limits<double>::max()}) {
    EXPECT_EQ(std::strtod(JsonNumber(value).c_str(), nullptr), value)
        << JsonNumber(value);
  }
}

TEST(JsonUtil, Arrays) {
  EXPECT_EQ(JsonArray(Vec3(1, 0.5, -2)), "[1, 0.5, -2]");
  EXPECT_EQ(JsonArray(std::vector<int>{}), "[]");
  EXPECT_EQ(JsonArray(std::vector<int>{3, 4}), "[3, 4]");
  EXPECT_EQ(JsonArray(std::vector<double>{0.25, NAN}), "[0.25, null]");
  EXPECT_EQ(JsonArray(std::vector<std::string>{"a", "\xFF"}),
            "[\"a\", \"\\\\xFF\"]");
}

}  // namespace
}  // namespace ciscal
