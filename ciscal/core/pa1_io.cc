#include "ciscal/core/pa1_io.h"

#include <glog/logging.h>

#include <sstream>

#include "ciscal/core/course_io.h"
#include "ciscal/core/course_io_internal.h"
#include "ciscal/core/error.h"
#include "ciscal/core/file_util.h"
#include "ciscal/core/output_files.h"
#include "ciscal/core/text_reader.h"

namespace ciscal {
namespace {

// Counts are bounded by TextReader::kMaxCount, so they fit an int.
int ToInt(long long count) { return static_cast<int>(count); }

// The post that "<EM|Optical> pivot post <actual|est> position" names, or
// nullptr when `label` is anything else. Plain word matching, not std::regex,
// whose backtracking overflows the stack on long lines.
std::optional<Vec3>* PostSlot(const std::string& label, Auxiliary* auxiliary) {
  std::istringstream words(label);
  std::string tracker, pivot, post, kind, position, extra;
  if (!(words >> tracker >> pivot >> post >> kind >> position) ||
      (words >> extra) || pivot != "pivot" || post != "post" ||
      position != "position") {
    return nullptr;
  }
  const bool actual = kind == "actual";
  if (!actual && kind != "est") return nullptr;
  if (tracker == "EM") {
    return actual ? &auxiliary->em_post_actual : &auxiliary->em_post_estimated;
  }
  if (tracker == "Optical") {
    return actual ? &auxiliary->opt_post_actual
                  : &auxiliary->opt_post_estimated;
  }
  return nullptr;
}

}  // namespace

CalBody ReadCalBody(const std::string& path) {
  TextReader reader(path);
  const auto n = reader.ReadHeader(3, "N_D, N_A, N_C, NAME");
  reader.ExpectPoints(n[0] + n[1] + n[2], "N_D + N_A + N_C");
  CalBody body;
  body.em_base_optical = reader.ReadPoints(ToInt(n[0]), "d_i");
  body.object_optical = reader.ReadPoints(ToInt(n[1]), "a_i");
  body.object_em = reader.ReadPoints(ToInt(n[2]), "c_i");
  reader.ExpectEnd("the c_i");
  return body;
}

std::vector<CalFrame> ReadCalReadings(const std::string& path) {
  TextReader reader(path);
  const auto n = reader.ReadHeader(4, "N_D, N_A, N_C, N_frames, NAME");
  reader.ExpectPoints((n[0] + n[1] + n[2]) * n[3],
                      "(N_D + N_A + N_C) * N_frames");
  std::vector<CalFrame> frames(n[3]);
  for (CalFrame& frame : frames) {
    frame.em_base_optical = reader.ReadPoints(ToInt(n[0]), "D_i");
    frame.object_optical = reader.ReadPoints(ToInt(n[1]), "A_i");
    frame.object_em = reader.ReadPoints(ToInt(n[2]), "C_i");
  }
  reader.ExpectEnd("the last frame");
  return frames;
}

EmPivot ReadEmPivot(const std::string& path) {
  return {
      ReadPointFrames(path, {"N_G, N_frames, NAME", "N_G * N_frames", "G_j"})};
}

std::vector<OptFrame> ReadOptPivot(const std::string& path) {
  TextReader reader(path);
  const auto n = reader.ReadHeader(3, "N_D, N_H, N_frames, NAME");
  reader.ExpectPoints((n[0] + n[1]) * n[2], "(N_D + N_H) * N_frames");
  std::vector<OptFrame> frames(n[2]);
  for (OptFrame& frame : frames) {
    frame.em_base_optical = reader.ReadPoints(ToInt(n[0]), "D_i");
    frame.probe_optical = reader.ReadPoints(ToInt(n[1]), "H_j");
  }
  reader.ExpectEnd("the last frame");
  return frames;
}

Output1 ReadOutput1(const std::string& path) {
  TextReader reader(path);
  const auto n = reader.ReadHeader(2, "N_C, N_frames, NAME");
  reader.ExpectPoints(2 + n[0] * n[1], "2 posts + N_C * N_frames");
  Output1 output;
  output.em_post = reader.ReadPoint("EM post");
  output.opt_post = reader.ReadPoint("optical post");
  output.c_expected.resize(n[1]);
  for (PointCloud& frame : output.c_expected) {
    frame = reader.ReadPoints(ToInt(n[0]), "C_i expected");
  }
  reader.ExpectEnd("the last frame");
  return output;
}

Auxiliary ReadAuxiliary(const std::string& path) {
  TextReader reader(path);
  // e.g. "EM pivot post actual position =   191.72,   200.48,   198.22"; the
  // generator's other lines are free text.
  Auxiliary auxiliary;
  bool found = false;
  std::string line;
  while (reader.NextLine(&line)) {
    const size_t equals = line.find('=');
    if (equals == std::string::npos) continue;
    std::optional<Vec3>* slot = PostSlot(line.substr(0, equals), &auxiliary);
    if (slot == nullptr) continue;
    *slot = reader.ParsePoint(line.substr(equals + 1), "post position");
    found = true;
  }
  if (!found) {
    reader.Fail(
        "expected a line \"EM|Optical pivot post actual|est position = x, "
        "y, z\", found none");
  }
  return auxiliary;
}

std::string CalBodyText(const std::string& path, const CalBody& body) {
  std::string out =
      CountsHeader({body.em_base_optical.size(), body.object_optical.size(),
                    body.object_em.size()},
                   path);
  AppendPoints(body.em_base_optical, &out);
  AppendPoints(body.object_optical, &out);
  AppendPoints(body.object_em, &out);
  return out;
}

void WriteCalBody(const std::string& path, const CalBody& body) {
  WriteFileAtomically(path, CalBodyText(path, body));
}

std::string CalReadingsText(const std::string& path,
                            const std::vector<CalFrame>& frames) {
  const auto d = [](const CalFrame& f) -> const PointCloud& {
    return f.em_base_optical;
  };
  const auto a = [](const CalFrame& f) -> const PointCloud& {
    return f.object_optical;
  };
  const auto c = [](const CalFrame& f) -> const PointCloud& {
    return f.object_em;
  };
  std::string out = CountsHeader(
      {CommonSize(frames, d), CommonSize(frames, a), CommonSize(frames, c),
       static_cast<long long>(frames.size())},
      path);
  for (const CalFrame& frame : frames) {
    AppendPoints(frame.em_base_optical, &out);
    AppendPoints(frame.object_optical, &out);
    AppendPoints(frame.object_em, &out);
  }
  return out;
}

void WriteCalReadings(const std::string& path,
                      const std::vector<CalFrame>& frames) {
  WriteFileAtomically(path, CalReadingsText(path, frames));
}

void WriteEmPivot(const std::string& path, const EmPivot& pivot) {
  WritePointFrames(path, pivot.frames);
}

std::string OptPivotText(const std::string& path,
                         const std::vector<OptFrame>& frames) {
  const auto d = [](const OptFrame& f) -> const PointCloud& {
    return f.em_base_optical;
  };
  const auto h = [](const OptFrame& f) -> const PointCloud& {
    return f.probe_optical;
  };
  std::string out = CountsHeader({CommonSize(frames, d), CommonSize(frames, h),
                                  static_cast<long long>(frames.size())},
                                 path);
  for (const OptFrame& frame : frames) {
    AppendPoints(frame.em_base_optical, &out);
    AppendPoints(frame.probe_optical, &out);
  }
  return out;
}

void WriteOptPivot(const std::string& path,
                   const std::vector<OptFrame>& frames) {
  WriteFileAtomically(path, OptPivotText(path, frames));
}

std::string Output1Text(const std::string& path, const Output1& output) {
  const auto c = [](const PointCloud& f) -> const PointCloud& { return f; };
  std::string out =
      CountsHeader({CommonSize(output.c_expected, c),
                    static_cast<long long>(output.c_expected.size())},
                   path);
  out += FormatPoint(output.em_post);
  out += FormatPoint(output.opt_post);
  for (const PointCloud& frame : output.c_expected) AppendPoints(frame, &out);
  return out;
}

void WriteOutput1(const std::string& path, const Output1& output) {
  WriteFileAtomically(path, Output1Text(path, output));
}

std::string AuxiliaryText(const std::string& path, const Auxiliary& auxiliary) {
  std::string out = BaseName(path) + "\n";
  const auto line = [&out](const char* label, const std::optional<Vec3>& p) {
    if (p) out += std::string(label) + " position = " + FormatPoint(*p);
  };
  line("EM pivot post actual", auxiliary.em_post_actual);
  line("EM pivot post est   ", auxiliary.em_post_estimated);
  line("Optical pivot post actual", auxiliary.opt_post_actual);
  line("Optical pivot post est   ", auxiliary.opt_post_estimated);
  return out;
}

void WriteAuxiliary(const std::string& path, const Auxiliary& auxiliary) {
  WriteFileAtomically(path, AuxiliaryText(path, auxiliary));
}

}  // namespace ciscal
