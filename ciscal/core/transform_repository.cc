#include "ciscal/core/transform_repository.h"

#include <glog/logging.h>

#include <cctype>
#include <map>
#include <queue>

namespace ciscal {

bool SplitTransformName(const std::string& name, std::string* from,
                        std::string* to) {
  int found = 0;
  for (size_t at = name.find("To", 1); at != std::string::npos;
       at = name.find("To", at + 1)) {
    const size_t next = at + 2;
    if (next < name.size() &&
        (std::isupper(static_cast<unsigned char>(name[next])) ||
         std::isdigit(static_cast<unsigned char>(name[next])))) {
      *from = name.substr(0, at);
      *to = name.substr(next);
      ++found;
    }
  }
  return found == 1;
}

std::vector<TransformStep> FindTransformChain(
    const std::vector<std::string>& stored, const std::string& from,
    const std::string& to) {
  // Per frame, the steps leaving it and the frame each leads to.
  std::map<std::string, std::vector<std::pair<TransformStep, std::string>>>
      edges;
  for (const std::string& name : stored) {
    std::string a, b;
    if (!SplitTransformName(name, &a, &b) || a == b) continue;
    edges[a].push_back({{name, false}, b});
    edges[b].push_back({{name, true}, a});
  }
  // Breadth-first from `from`; `reached` holds the step into each frame.
  std::map<std::string, std::pair<TransformStep, std::string>> reached;
  std::queue<std::string> queue;
  queue.push(from);
  reached[from];
  while (!queue.empty() && reached.count(to) == 0) {
    const std::string frame = queue.front();
    queue.pop();
    for (const auto& [step, next] : edges[frame]) {
      if (reached.emplace(next, std::make_pair(step, frame)).second) {
        queue.push(next);
      }
    }
  }
  std::vector<TransformStep> chain;
  if (from == to || reached.count(to) == 0) return chain;
  for (std::string frame = to; frame != from;) {
    const auto& [step, previous] = reached.at(frame);
    chain.insert(chain.begin(), step);
    frame = previous;
  }
  return chain;
}

Rigid3 ComposeTransformChain(const std::vector<TransformStep>& chain,
                             const std::vector<Rigid3>& transforms) {
  CHECK_EQ(chain.size(), transforms.size());
  Rigid3 composed = Rigid3::Identity();
  for (size_t i = 0; i < chain.size(); ++i) {
    composed = (chain[i].inverted ? transforms[i].inverse() : transforms[i]) *
               composed;
  }
  return composed;
}

std::string DescribeTransformChain(const std::vector<TransformStep>& chain) {
  std::string text;
  for (auto step = chain.rbegin(); step != chain.rend(); ++step) {
    text += (text.empty() ? "" : " * ") + step->name +
            (step->inverted ? "^-1" : "");
  }
  return text;
}

}  // namespace ciscal
