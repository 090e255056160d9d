#ifndef CISCAL_CORE_COURSE_IO_INTERNAL_H_
#define CISCAL_CORE_COURSE_IO_INTERNAL_H_

// Helpers of the course writers, not installed: glog stays a private
// dependency of ciscal_core.

#include <glog/logging.h>

#include <vector>

namespace ciscal {

// The common size of `getter(frame)` over the frames (CHECKed), 0 if none.
template <typename Frame, typename Getter>
int CommonSize(const std::vector<Frame>& frames, Getter getter) {
  if (frames.empty()) return 0;
  const int size = getter(frames[0]).size();
  for (const Frame& frame : frames) CHECK_EQ(getter(frame).size(), size);
  return size;
}

}  // namespace ciscal

#endif  // CISCAL_CORE_COURSE_IO_INTERNAL_H_
