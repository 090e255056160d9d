// libFuzzer target for one course reader, chosen at compile time by
// CISCAL_FUZZ_KIND (CalBody, CalReadings, EmPivot, OptPivot, Output1 or
// Auxiliary: the Read<KIND>/Write<KIND> pair of ciscal/core/pa1_io.h;
// CtFiducials, EmFiducials, EmNav, Output2 or Auxiliary2: those of
// ciscal/core/pa2_io.h).
//
// Every input must either be refused with InputError or be read into finite
// values that the matching writer writes and the reader reads back to the
// same shape and values (to the writer's two decimals). Anything else, a
// crash, a sanitizer report, another exception, a hang, is a finding.

#include <glog/logging.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "ciscal/core/error.h"
#include "ciscal/core/pa1_io.h"
#include "ciscal/core/pa2_io.h"
#include "fuzz/work_dir.h"

#define CISCAL_CONCAT_INNER(a, b) a##b
#define CISCAL_CONCAT(a, b) CISCAL_CONCAT_INNER(a, b)
#define CISCAL_READ CISCAL_CONCAT(Read, CISCAL_FUZZ_KIND)
#define CISCAL_WRITE CISCAL_CONCAT(Write, CISCAL_FUZZ_KIND)

namespace ciscal {
namespace {

// Every coordinate a reader returned, in file order. Each target uses one
// Values overload.
void Append(const PointCloud& cloud, std::vector<double>* out) {
  out->insert(out->end(), cloud.points().data(),
              cloud.points().data() + cloud.points().size());
}
void Append(const std::optional<Vec3>& point, std::vector<double>* out) {
  // A missing post counts as a marker value so that presence is compared.
  if (point) {
    out->insert(out->end(), point->data(), point->data() + 3);
  } else {
    out->push_back(-1e300);
  }
}
[[maybe_unused]] std::vector<double> Values(const CalBody& body) {
  std::vector<double> out;
  Append(body.em_base_optical, &out);
  Append(body.object_optical, &out);
  Append(body.object_em, &out);
  return out;
}
[[maybe_unused]] std::vector<double> Values(
    const std::vector<CalFrame>& frames) {
  std::vector<double> out;
  for (const CalFrame& frame : frames) {
    Append(frame.em_base_optical, &out);
    Append(frame.object_optical, &out);
    Append(frame.object_em, &out);
  }
  return out;
}
[[maybe_unused]] std::vector<double> Values(const EmPivot& pivot) {
  std::vector<double> out;
  for (const PointCloud& frame : pivot.frames) Append(frame, &out);
  return out;
}
[[maybe_unused]] std::vector<double> Values(
    const std::vector<OptFrame>& frames) {
  std::vector<double> out;
  for (const OptFrame& frame : frames) {
    Append(frame.em_base_optical, &out);
    Append(frame.probe_optical, &out);
  }
  return out;
}
[[maybe_unused]] std::vector<double> Values(const Output1& output) {
  std::vector<double> out(output.em_post.data(), output.em_post.data() + 3);
  out.insert(out.end(), output.opt_post.data(), output.opt_post.data() + 3);
  for (const PointCloud& frame : output.c_expected) Append(frame, &out);
  return out;
}
[[maybe_unused]] std::vector<double> Values(const Auxiliary& auxiliary) {
  std::vector<double> out;
  Append(auxiliary.em_post_actual, &out);
  Append(auxiliary.em_post_estimated, &out);
  Append(auxiliary.opt_post_actual, &out);
  Append(auxiliary.opt_post_estimated, &out);
  return out;
}

[[maybe_unused]] std::vector<double> Values(const PointCloud& points) {
  std::vector<double> out;
  Append(points, &out);
  return out;
}
[[maybe_unused]] std::vector<double> Values(
    const std::vector<PointCloud>& frames) {
  std::vector<double> out;
  for (const PointCloud& frame : frames) Append(frame, &out);
  return out;
}
void Append(const std::optional<Rigid3>& transform, std::vector<double>* out) {
  if (transform) {
    out->insert(out->end(), transform->matrix().data(),
                transform->matrix().data() + 16);
  } else {
    out->push_back(-1e300);
  }
}
[[maybe_unused]] std::vector<double> Values(const Auxiliary2& auxiliary) {
  std::vector<double> out;
  Append(auxiliary.course_ct_to_em, &out);
  Append(auxiliary.course_registration_error, &out);
  for (const NavTruth& nav : auxiliary.nav) {
    out.insert(out.end(), nav.tip_in_em.data(), nav.tip_in_em.data() + 3);
    out.insert(out.end(), nav.tip_in_ct.data(), nav.tip_in_ct.data() + 3);
    Append(nav.course_tip_in_ct, &out);
  }
  return out;
}

}  // namespace
}  // namespace ciscal

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ciscal;
  static const WorkDir dir;
  const std::string input = dir.path() + "/input.txt";
  const std::string output = dir.path() + "/output.txt";
  std::ofstream(input, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), size);
  try {
    const auto read = CISCAL_READ(input);
    const std::vector<double> values = Values(read);
    for (double v : values) CHECK(std::isfinite(v)) << "non-finite value read";
    CISCAL_WRITE(output, read);
    const std::vector<double> again = Values(CISCAL_READ(output));
    CHECK_EQ(again.size(), values.size()) << "round trip changed the shape";
    for (size_t i = 0; i < values.size(); ++i) {
      CHECK_LE(std::fabs(again[i] - values[i]), 0.005 + 1e-6)
          << "round trip changed value " << i;
    }
  } catch (const InputError&) {
    // Refused with a message: the expected answer to a bad file.
  }
  return 0;
}
