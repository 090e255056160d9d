#include "ciscal/core/json_util.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace ciscal {
namespace {

// The length of the valid UTF-8 sequence starting at text[i], or 0 (RFC 3629:
// no overlong forms, no surrogates, nothing above U+10FFFF).
size_t Utf8Length(const std::string& text, size_t i) {
  const auto byte = [&](size_t k) {
    return k < text.size() ? static_cast<unsigned char>(text[k]) : 0u;
  };
  const unsigned c = byte(i);
  const auto continuation = [&](size_t k) { return (byte(k) & 0xC0) == 0x80; };
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) return continuation(i + 1) ? 2 : 0;
  if (c >= 0xE0 && c <= 0xEF) {
    const unsigned c1 = byte(i + 1);
    if ((c == 0xE0 && c1 < 0xA0) || (c == 0xED && c1 > 0x9F)) return 0;
    return continuation(i + 1) && continuation(i + 2) ? 3 : 0;
  }
  if (c >= 0xF0 && c <= 0xF4) {
    const unsigned c1 = byte(i + 1);
    if ((c == 0xF0 && c1 < 0x90) || (c == 0xF4 && c1 > 0x8F)) return 0;
    return continuation(i + 1) && continuation(i + 2) && continuation(i + 3)
               ? 4
               : 0;
  }
  return 0;
}

template <typename T, typename Format>
std::string Join(const std::vector<T>& values, const Format& format) {
  std::string out = "[";
  for (size_t i = 0; i < values.size(); ++i) {
    out += (i ? ", " : "") + format(values[i]);
  }
  return out + "]";
}

}  // namespace

std::string JsonString(const std::string& text) {
  std::string out = "\"";
  char escaped[16];
  for (size_t i = 0; i < text.size();) {
    const unsigned char c = text[i];
    const size_t length = Utf8Length(text, i);
    if (length == 0) {
      std::snprintf(escaped, sizeof(escaped), "\\\\x%02X", c);
      out += escaped;
      ++i;
    } else if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
      ++i;
    } else if (c < 0x20 || c == 0x7F) {
      std::snprintf(escaped, sizeof(escaped), "\\u%04X", c);
      out += escaped;
      ++i;
    } else {
      out.append(text, i, length);
      i += length;
    }
  }
  return out + "\"";
}

std::string JsonNumber(double value) {
  if (!std::isfinite(value)) return "null";
  char buffer[32];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", digits, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  return buffer;
}

std::string JsonArray(const Vec3& v) {
  return "[" + JsonNumber(v.x()) + ", " + JsonNumber(v.y()) + ", " +
         JsonNumber(v.z()) + "]";
}

std::string JsonArray(const std::vector<double>& values) {
  return Join(values, [](double v) { return JsonNumber(v); });
}

std::string JsonArray(const std::vector<int>& values) {
  return Join(values, [](int v) { return std::to_string(v); });
}

std::string JsonArray(const std::vector<std::string>& values) {
  return Join(values, [](const std::string& v) { return JsonString(v); });
}

}  // namespace ciscal
