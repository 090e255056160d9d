#ifndef CISCAL_CORE_POSE_IO_INTERNAL_H_
#define CISCAL_CORE_POSE_IO_INTERNAL_H_

// Helpers shared by the pose readers (pose_io.cc, ndi_tooltracker_csv.cc,
// transform_repository.cc); not part of the library's interface.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "ciscal/core/pose_io.h"

namespace ciscal {
namespace pose_io_internal {

std::string Lower(std::string text);
bool EndsWith(const std::string& text, const std::string& suffix);

// CSV fields of one line, trimmed, surrounding double quotes removed; only
// the first `max_fields` are split (a line of a hundred million commas took
// gigabytes).
std::vector<std::string> SplitCsv(const std::string& line,
                                  size_t max_fields = SIZE_MAX);

// Checks that `m` is a rigid transform within kRigidTolerance; returns the
// problem (empty when rigid) and sets *pose to it with its rotation made
// exactly orthonormal.
std::string ToRigid(const Eigen::Matrix4d& m, Rigid3* pose);

// The pose of a unit quaternion (q0 the scalar part) and a translation in
// mm; returns the problem (empty when valid): a norm off 1 by more than
// kRigidTolerance, a translation beyond +-1e9 mm.
std::string PoseFromQuaternion(double q0, double qx, double qy, double qz,
                               const Vec3& translation, Rigid3* pose);

// Whether `m` is exactly the identity: what trackers and their software
// write in place of a pose they do not have.
bool IsIdentityPlaceholder(const Eigen::Matrix4d& m);

// Appends a pose with its position in the source and the user's frame id.
void AddPose(const Rigid3& pose, int frame_index, const std::string& frame_id,
             PoseRecording* recording);

}  // namespace pose_io_internal
}  // namespace ciscal

#endif  // CISCAL_CORE_POSE_IO_INTERNAL_H_
