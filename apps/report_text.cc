#include "apps/report_text.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace ciscal {
namespace {

template <typename Container>
std::string NumberList(const Container& values) {
  std::string out = "[";
  for (size_t i = 0; i < values.size(); ++i) {
    out += (i ? ", " : "") + JsonNumber(values[i]);
  }
  return out + "]";
}

}  // namespace

std::string Printf(const char* format, ...) {
  char buffer[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof(buffer), format, args);
  va_end(args);
  return buffer;
}

std::string JsonNumber(double value) {
  if (!std::isfinite(value)) return "null";
  return Printf("%.10g", value);
}

std::string JsonArray(const Vec3& v) {
  return "[" + JsonNumber(v.x()) + ", " + JsonNumber(v.y()) + ", " +
         JsonNumber(v.z()) + "]";
}

std::string JsonList(const std::vector<double>& values) {
  return NumberList(values);
}

std::string JsonList(const std::vector<int>& values) {
  return NumberList(values);
}

std::string JsonString(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += Printf("\\u%04x", c);
    } else {
      out += c;
    }
  }
  return out + "\"";
}

}  // namespace ciscal
