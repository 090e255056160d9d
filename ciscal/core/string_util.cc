#include "ciscal/core/string_util.h"

#include <cstdarg>
#include <cstdio>

namespace ciscal {

std::string StringPrintf(const char* format, ...) {
  char buffer[256];
  va_list args;
  va_start(args, format);
  va_list again;
  va_copy(again, args);
  const int n = std::vsnprintf(buffer, sizeof(buffer), format, args);
  va_end(args);
  std::string text;
  if (n >= 0 && static_cast<size_t>(n) < sizeof(buffer)) {
    text.assign(buffer, n);
  } else if (n >= 0) {
    text.resize(n + 1);
    std::vsnprintf(text.data(), text.size(), format, again);
    text.resize(n);
  }
  va_end(again);
  return text;
}

std::string Join(const std::vector<std::string>& parts,
                 const std::string& separator) {
  std::string joined;
  for (size_t i = 0; i < parts.size(); ++i) {
    if (i > 0) joined += separator;
    joined += parts[i];
  }
  return joined;
}

}  // namespace ciscal
