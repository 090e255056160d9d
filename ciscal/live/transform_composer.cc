#include "ciscal/live/transform_composer.h"

namespace ciscal {

TransformComposer::TransformComposer(const std::string& name) : name_(name) {
  const std::string suffix = "Transform";
  if (name_.size() > suffix.size() &&
      name_.compare(name_.size() - suffix.size(), suffix.size(), suffix) == 0) {
    name_.resize(name_.size() - suffix.size());
  }
  SplitTransformName(name_, &from_, &to_);
}

void TransformComposer::UpdateChain() {
  if (latest_.count(name_)) {
    chain_ = {{name_, false}};
    return;
  }
  if (from_.empty()) return;
  std::vector<std::string> names;
  for (const auto& entry : latest_) names.push_back(entry.first);
  chain_ = FindTransformChain(names, from_, to_);
}

std::optional<Rigid3> TransformComposer::Add(const std::string& transform,
                                             double timestamp_s,
                                             const Rigid3& pose, bool valid) {
  auto at = latest_.find(transform);
  if (at == latest_.end()) {
    if (latest_.size() >= kMaxNames) return std::nullopt;
    at = latest_.emplace(transform, Latest()).first;
    UpdateChain();
  }
  at->second = {timestamp_s, pose, valid};
  if (chain_.empty() || last_composed_s_ == timestamp_s) return std::nullopt;
  std::vector<Rigid3> parts;
  for (const TransformStep& step : chain_) {
    const Latest& part = latest_.at(step.name);
    if (!part.valid || part.timestamp_s != timestamp_s) return std::nullopt;
    parts.push_back(part.pose);
  }
  last_composed_s_ = timestamp_s;
  return ComposeTransformChain(chain_, parts);
}

std::string TransformComposer::ChainDescription() const {
  return chain_.empty() ? "" : DescribeTransformChain(chain_);
}

}  // namespace ciscal
