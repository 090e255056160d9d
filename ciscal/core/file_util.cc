#include "ciscal/core/file_util.h"

#include "ciscal/core/output_files.h"

namespace ciscal {

void WriteFileAtomically(const std::string& path, const std::string& content) {
  WriteFileWhole(path, content);
}

std::string BaseName(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace ciscal
