#ifndef CISCAL_CORE_STRING_UTIL_H_
#define CISCAL_CORE_STRING_UTIL_H_

#include <string>
#include <vector>

namespace ciscal {

// printf into a std::string, of any length.
std::string StringPrintf(const char* format, ...)
    __attribute__((format(printf, 1, 2)));

// The parts with `separator` between them ("a, b, c").
std::string Join(const std::vector<std::string>& parts,
                 const std::string& separator = ", ");

}  // namespace ciscal

#endif  // CISCAL_CORE_STRING_UTIL_H_
