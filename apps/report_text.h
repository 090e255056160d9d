#ifndef CISCAL_APPS_REPORT_TEXT_H_
#define CISCAL_APPS_REPORT_TEXT_H_

#include <string>
#include <vector>

#include "core/point_cloud.h"

namespace ciscal {

// Text pieces shared by the apps' reports.

// printf into a string (up to 511 characters).
std::string Printf(const char* format, ...)
    __attribute__((format(printf, 1, 2)));

// JSON values: a finite number (%.10g, else null), a 3-vector, a list of
// numbers, a quoted string with escapes.
std::string JsonNumber(double value);
std::string JsonArray(const Vec3& v);
std::string JsonList(const std::vector<double>& values);
std::string JsonList(const std::vector<int>& values);
std::string JsonString(const std::string& text);

}  // namespace ciscal

#endif  // CISCAL_APPS_REPORT_TEXT_H_
