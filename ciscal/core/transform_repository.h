#ifndef CISCAL_CORE_TRANSFORM_REPOSITORY_H_
#define CISCAL_CORE_TRANSFORM_REPOSITORY_H_

#include <string>
#include <vector>

#include "ciscal/core/point_cloud.h"

namespace ciscal {

// Chains of named coordinate transforms, as PLUS's transform repository
// (vtkIGSIOTransformRepository) resolves them. A transform is named
// "<From>To<To>" (e.g. StylusToTracker: stylus coordinates to tracker
// coordinates) and every stored transform is usable in both directions, so
// a transform the file does not hold, e.g. StylusToReference, is composed
// from StylusToTracker and ReferenceToTracker:
//
//   StylusToReference = ReferenceToTracker^-1 * StylusToTracker.
//
// PLUS searches the graph of frames for a path; the chain here is the
// shortest one (the only one when, as PLUS requires, the transforms form a
// tree). A composed frame is valid only when every transform used is.

// Splits "StylusToReference" into "Stylus" and "Reference": at a "To"
// followed by a capital letter or digit, with a non-empty name before it.
// Returns false when there is no such place or more than one (e.g.
// "ToolToTracker" has one, "AToBToC" two).
bool SplitTransformName(const std::string& name, std::string* from,
                        std::string* to);

// One step of a chain: a stored transform, used as stored or inverted.
struct TransformStep {
  std::string name;  // e.g. "ReferenceToTracker"
  bool inverted = false;
};

// The shortest chain of `stored` transforms leading from frame `from` to
// frame `to`, first step first; empty when there is none (or from == to).
// Stored names that do not split into two frames are not used.
std::vector<TransformStep> FindTransformChain(
    const std::vector<std::string>& stored, const std::string& from,
    const std::string& to);

// The composed transform: `transforms[i]` is the stored transform of
// chain[i] (not yet inverted).
Rigid3 ComposeTransformChain(const std::vector<TransformStep>& chain,
                             const std::vector<Rigid3>& transforms);

// "ReferenceToTracker^-1 * StylusToTracker" (the last step first, as the
// product is written).
std::string DescribeTransformChain(const std::vector<TransformStep>& chain);

}  // namespace ciscal

#endif  // CISCAL_CORE_TRANSFORM_REPOSITORY_H_
