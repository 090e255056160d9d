#ifndef CISCAL_CORE_JSON_UTIL_H_
#define CISCAL_CORE_JSON_UTIL_H_

#include <string>
#include <vector>

#include "ciscal/core/point_cloud.h"

namespace ciscal {

// JSON text for the apps' reports (RFC 8259).

// A string literal: `"` and `\` escaped, control characters as \uXXXX, valid
// UTF-8 kept as it is. A byte that is not part of valid UTF-8 (a file name
// in Latin-1, say) cannot be represented in JSON; it is written as the text
// \xNN (JSON "\\xNN"), so that the output stays valid UTF-8 and the byte
// stays visible.
std::string JsonString(const std::string& text);

// A number with the fewest significant digits (at most 17) that read back as
// exactly `value`; null for NaN and infinities, which JSON lacks.
std::string JsonNumber(double value);

std::string JsonArray(const Vec3& v);
std::string JsonArray(const std::vector<double>& values);
std::string JsonArray(const std::vector<int>& values);
std::string JsonArray(const std::vector<std::string>& values);

}  // namespace ciscal

#endif  // CISCAL_CORE_JSON_UTIL_H_
