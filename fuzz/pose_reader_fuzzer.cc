// libFuzzer target for one pose reader of ciscal/core/pose_io.h, chosen at
// compile time by CISCAL_FUZZ_POSE_FORMAT: Matrices, Plus, Csv (the simple CSV
// reader) or Ndi (NDI ToolTracker's CSV export).
//
// Every input must either be refused with InputError or be read into a
// consistent recording: rigid, finite poses, one frame index and id per
// pose, markers either absent or one finite 3xM cloud per pose. A matrices,
// PLUS or CSV recording must survive its own writer: read back, every pose
// comes back to the writer's precision, in the same order (a pose that
// the writer's rounding turns into an exact identity comes back as a
// skipped placeholder). Anything else is a finding.

#include <glog/logging.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "ciscal/core/error.h"
#include "ciscal/core/pose_io.h"
#include "fuzz/work_dir.h"

#define CISCAL_POSE_STRINGIFY_INNER(a) #a
#define CISCAL_POSE_STRINGIFY(a) CISCAL_POSE_STRINGIFY_INNER(a)

namespace ciscal {
namespace {

enum class Kind { kMatrices, kPlus, kCsv, kNdi };

constexpr Kind kKind = [] {
  constexpr std::string_view name =
      CISCAL_POSE_STRINGIFY(CISCAL_FUZZ_POSE_FORMAT);
  if (name == "Matrices") return Kind::kMatrices;
  if (name == "Plus") return Kind::kPlus;
  if (name == "Csv") return Kind::kCsv;
  return Kind::kNdi;
}();

void CheckConsistent(const PoseRecording& rec) {
  CHECK_EQ(rec.frame_indices.size(), rec.poses.size());
  CHECK_EQ(rec.frame_ids.size(), rec.poses.size());
  CHECK(rec.tracking_error_mm.empty() ||
        rec.tracking_error_mm.size() == rec.poses.size());
  CHECK(rec.timestamps_s.empty() ||
        rec.timestamps_s.size() == rec.poses.size());
  CHECK_EQ(rec.marker_poses.size(), rec.markers.size());
  for (size_t i = 0; i < rec.marker_poses.size(); ++i) {
    CHECK(rec.marker_poses[i] >= 0 &&
          rec.marker_poses[i] < static_cast<int>(rec.poses.size()) &&
          (i == 0 || rec.marker_poses[i] > rec.marker_poses[i - 1]))
        << "marker_poses not ascending pose indices";
    CHECK_EQ(rec.markers[i].size(), rec.markers[0].size());
  }
  for (const Rigid3& pose : rec.poses) {
    CHECK(pose.matrix().allFinite()) << "non-finite pose";
    const Eigen::Matrix3d r = pose.linear();
    CHECK((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() < 1e-9)
        << "pose not rigid";
    CHECK_GT(r.determinant(), 0.0);
  }
  for (double error : rec.tracking_error_mm) {
    CHECK(std::isfinite(error) && error >= 0.0);
  }
  for (const PointCloud& markers : rec.markers) {
    CHECK(markers.points().allFinite()) << "non-finite marker";
  }
}

// Reads back what the writer made of `rec` and compares pose by pose.
void CheckRoundTrip(const PoseRecording& rec, const std::string& path,
                    double tolerance) {
  if (kKind == Kind::kMatrices) WritePoseMatrices(path, rec);
  if (kKind == Kind::kPlus) WritePlusSequence(path, rec, "StylusToReference");
  if (kKind == Kind::kCsv) WritePoseCsv(path, rec);
  PoseReadOptions options;
  options.format = kKind == Kind::kMatrices ? PoseFormat::kMatrices
                   : kKind == Kind::kPlus   ? PoseFormat::kPlus
                                            : PoseFormat::kCsv;
  PoseRecording again;
  try {
    again = ReadPoseRecording(path, options);
  } catch (const InputError& error) {
    // Only a recording with no pose left may fail (no matrix in the file).
    CHECK(rec.poses.empty()) << "round trip refused: " << error.what();
    return;
  }
  CheckConsistent(again);
  size_t j = 0;
  for (size_t i = 0; i < rec.poses.size(); ++i) {
    if (j < again.poses.size() &&
        (rec.poses[i].matrix() - again.poses[j].matrix())
                .cwiseAbs()
                .maxCoeff() <= tolerance) {
      ++j;
      continue;
    }
    // Rounded to an exact identity: a placeholder now.
    CHECK((rec.poses[i].matrix() - Eigen::Matrix4d::Identity())
              .cwiseAbs()
              .maxCoeff() <= tolerance)
        << "round trip changed pose " << i;
  }
  CHECK_EQ(j, again.poses.size()) << "round trip added poses";
}

}  // namespace
}  // namespace ciscal

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ciscal;
  static const WorkDir dir;
  const std::string input =
      dir.path() + (kKind == Kind::kPlus ? "/input.mha" : "/input.csv");
  const std::string output =
      dir.path() + (kKind == Kind::kPlus ? "/output.mha" : "/output.txt");
  std::ofstream(input, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), size);
  // PLUS: the only transform, and one composed through a chain; NDI: the
  // only tool, and one chosen by name.
  const std::vector<std::string> choices =
      kKind == Kind::kPlus  ? std::vector<std::string>{"", "StylusToReference"}
      : kKind == Kind::kNdi ? std::vector<std::string>{"", "Port 2"}
                            : std::vector<std::string>{""};
  for (const std::string& choice : choices) {
    PoseReadOptions options;
    options.format = kKind == Kind::kMatrices ? PoseFormat::kMatrices
                     : kKind == Kind::kPlus   ? PoseFormat::kPlus
                                              : PoseFormat::kCsv;
    if (kKind == Kind::kPlus) options.transform_name = choice;
    if (kKind == Kind::kNdi) options.tool = choice;
    try {
      const PoseRecording rec = ReadPoseRecording(input, options);
      CheckConsistent(rec);
      // Matrices and PLUS print 9 decimals; CSV 6 (quaternions) and 4 (mm):
      // the tolerance scales with the translation printed.
      double largest = 1.0;
      for (const Rigid3& pose : rec.poses) {
        largest = std::max(largest, pose.translation().cwiseAbs().maxCoeff());
      }
      if (kKind == Kind::kMatrices || kKind == Kind::kPlus) {
        CheckRoundTrip(rec, output, 1e-8 + 1e-15 * largest);
      } else if (kKind == Kind::kCsv) {
        CheckRoundTrip(rec, output, 5e-5 + 1e-15 * largest);
      }
    } catch (const InputError&) {
      // Refused with a message: the expected answer to a bad file.
    }
  }
  return 0;
}
