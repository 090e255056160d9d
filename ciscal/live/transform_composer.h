#ifndef CISCAL_LIVE_TRANSFORM_COMPOSER_H_
#define CISCAL_LIVE_TRANSFORM_COMPOSER_H_

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/core/transform_repository.h"

namespace ciscal {

// Composes one named transform from a stream of stored ones, as a tracker
// server sends them: each message carries one transform (PLUS names it,
// e.g. StylusToTracker) with the tracker frame's timestamp, and every
// transform of one frame has the same timestamp. A frame of the requested
// transform (e.g. StylusToReference) is complete when every transform of its
// chain (ciscal/core/transform_repository.h, as the offline PLUS reader
// composes it) has arrived with the same timestamp; it is composed then, once
// per timestamp. A transform sent invalid (PLUS's identity placeholder) makes
// that frame incomplete.
class TransformComposer {
 public:
  // `name` as "StylusToReference" (a trailing "Transform" is dropped).
  explicit TransformComposer(const std::string& name);

  // One arriving transform; returns the composed pose when it completes a
  // frame of the requested transform.
  std::optional<Rigid3> Add(const std::string& transform, double timestamp_s,
                            const Rigid3& pose, bool valid = true);

  const std::string& name() const { return name_; }
  // The chain in use, e.g. "ReferenceToTracker^-1 * StylusToTracker";
  // empty while none leads to the requested transform.
  std::string ChainDescription() const;
  // Names beyond kMaxNames are ignored (a bounded map for any stream).
  static constexpr size_t kMaxNames = 256;

 private:
  struct Latest {
    double timestamp_s = 0.0;
    Rigid3 pose = Rigid3::Identity();
    bool valid = false;
  };
  void UpdateChain();

  std::string name_, from_, to_;
  std::map<std::string, Latest> latest_;
  std::vector<TransformStep> chain_;
  std::optional<double> last_composed_s_;
};

}  // namespace ciscal

#endif  // CISCAL_LIVE_TRANSFORM_COMPOSER_H_
