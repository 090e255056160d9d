// The honesty of the claimed uncertainty on a real recording without ground
// truth (issue 11): the recording is split into contiguous parts (halves,
// quarters), each part is calibrated alone, and the parts' posts are
// compared with their own claimed sigmas (solvers/split_consistency.h).
// About 1 is honest; today's independent-frame sigmas give 5.8-22.
//
//   real_recording --poses=../shared/data/real/sksurgery-pivot-1151

#include <gflags/gflags.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/pose_io.h"
#include "solvers/pivot_correlated_covariance.h"
#include "solvers/pivot_estimate.h"
#include "solvers/split_consistency.h"

DEFINE_string(poses, "../shared/data/real/sksurgery-pivot-1151",
              "the pose recording (file or folder)");
DEFINE_string(parts, "1,2,4", "numbers of contiguous parts to split into");

namespace ciscal {
namespace {

struct Method {
  std::string name;
  PivotMethod method;
  LossOptions loss;
};

struct PartResult {
  Vec3 post;
  Vec3 sigma_iid;
  Vec3 sigma_hac;
  CorrelatedPivotUncertainty hac;
};

PartResult Calibrate(const std::vector<Rigid3>& poses, const Method& method) {
  RefineOptions refine;
  refine.loss = method.loss;
  const PivotEstimate estimate =
      EstimatePivotFromPoses(poses, method.method, refine);
  PartResult result;
  result.post = estimate.pivot.post;
  result.sigma_iid = estimate.post.sigma_mm;
  const LossOptions used =
      method.method == PivotMethod::kAlgebraic ? LossOptions{} : method.loss;
  result.hac = PoseModelCorrelatedUncertainty(poses, estimate, used);
  result.sigma_hac = result.hac.post.sigma_mm;
  return result;
}

int Run() {
  const PoseRecording recording = ReadPoseRecording(FLAGS_poses);
  const std::vector<Rigid3>& poses = recording.poses;
  std::printf("%s: %zu poses\n", FLAGS_poses.c_str(), poses.size());
  const std::vector<Method> methods = {
      {"closed form", PivotMethod::kAlgebraic, {}},
      {"pose trivial", PivotMethod::kPose, {}},
      {"pose cauchy 1", PivotMethod::kPose, {"cauchy", 1.0, 1.0}},
      {"pose cauchy 5", PivotMethod::kPose, {"cauchy", 5.0, 1.0}},
  };
  std::vector<int> part_counts;
  for (size_t pos = 0; pos < FLAGS_parts.size();) {
    const size_t comma = FLAGS_parts.find(',', pos);
    part_counts.push_back(std::stoi(FLAGS_parts.substr(pos, comma - pos)));
    pos = comma == std::string::npos ? FLAGS_parts.size() : comma + 1;
  }
  for (const Method& method : methods) {
    std::printf("\n%s\n", method.name.c_str());
    for (int k : part_counts) {
      std::vector<Vec3> posts, sigmas_iid, sigmas_hac;
      for (const auto& [begin, end] : ContiguousParts(poses.size(), k)) {
        const std::vector<Rigid3> part(poses.begin() + begin,
                                       poses.begin() + end);
        const auto start = std::chrono::steady_clock::now();
        const PartResult r = Calibrate(part, method);
        const double ms = std::chrono::duration<double, std::milli>(
                              std::chrono::steady_clock::now() - start)
                              .count();
        posts.push_back(r.post);
        sigmas_iid.push_back(r.sigma_iid);
        sigmas_hac.push_back(r.sigma_hac);
        std::printf(
            "  frames %4d-%4d post %9.3f %9.3f %9.3f  sigma iid %.3f %.3f "
            "%.3f  hac %.3f %.3f %.3f  L %3d rho %.3f Neff %6.1f nu %5.1f "
            "%.2f ms\n",
            begin, end - 1, r.post.x(), r.post.y(), r.post.z(), r.sigma_iid.x(),
            r.sigma_iid.y(), r.sigma_iid.z(), r.sigma_hac.x(), r.sigma_hac.y(),
            r.sigma_hac.z(), r.hac.bandwidth_frames, r.hac.lag1_autocorrelation,
            r.hac.effective_frames, r.hac.degrees_of_freedom, ms);
      }
      if (k >= 2) {
        std::printf("  %d parts: scatter / sigma  iid %.2f  hac %.2f\n", k,
                    SplitScatter(posts, sigmas_iid),
                    SplitScatter(posts, sigmas_hac));
      }
    }
  }
  return 0;
}

}  // namespace
}  // namespace ciscal

int main(int argc, char** argv) {
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  try {
    return ciscal::Run();
  } catch (const ciscal::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
