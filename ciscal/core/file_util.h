#ifndef CISCAL_CORE_FILE_UTIL_H_
#define CISCAL_CORE_FILE_UTIL_H_

#include <string>

namespace ciscal {

// Writes `content` to `path` whole or not at all (WriteFileWhole,
// ciscal/core/output_files.h: a short temporary name in the same folder and a
// rename; the temporary is removed on failure and on SIGINT, SIGTERM, SIGHUP,
// SIGQUIT). Throws InputError when the file cannot be created or written.
void WriteFileAtomically(const std::string& path, const std::string& content);

// The last path component ("dir/pa1-debug-a" -> "pa1-debug-a").
std::string BaseName(const std::string& path);

}  // namespace ciscal

#endif  // CISCAL_CORE_FILE_UTIL_H_
