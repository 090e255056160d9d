#include "ciscal/pa1/pa1_input.h"

#include "ciscal/core/error.h"
#include "ciscal/core/text_reader.h"

namespace ciscal {
namespace {

// `file`'s header count `field` must equal the calbody's.
void CheckCount(const std::string& file, const std::string& field,
                long long expected, long long found) {
  if (expected != found) {
    throw InputError(PathForMessage(file) +
                     ":1: inconsistent data set: " + field + " is " +
                     std::to_string(found) + " but the calbody's is " +
                     std::to_string(expected) + "; they must agree");
  }
}

// Compares the headers' marker counts before any file is parsed, so that a
// mismatch in a large data set is found at once.
void CheckHeaders(const std::string& file_root) {
  const auto calbody =
      PeekHeader(file_root + "-calbody.txt", 3, "N_D, N_A, N_C, NAME");
  const auto calreadings = PeekHeader(file_root + "-calreadings.txt", 4,
                                      "N_D, N_A, N_C, N_frames, NAME");
  const auto optpivot =
      PeekHeader(file_root + "-optpivot.txt", 3, "N_D, N_H, N_frames, NAME");
  if (!calbody) return;
  if (calreadings) {
    const std::string file = file_root + "-calreadings.txt";
    CheckCount(file, "N_D", (*calbody)[0], (*calreadings)[0]);
    CheckCount(file, "N_A", (*calbody)[1], (*calreadings)[1]);
    CheckCount(file, "N_C", (*calbody)[2], (*calreadings)[2]);
  }
  if (optpivot) {
    CheckCount(file_root + "-optpivot.txt", "N_D", (*calbody)[0],
               (*optpivot)[0]);
  }
}

}  // namespace

Pa1Input ReadPa1Input(const std::string& file_root) {
  CheckHeaders(file_root);
  Pa1Input input;
  input.calbody = ReadCalBody(file_root + "-calbody.txt");
  input.calreadings = ReadCalReadings(file_root + "-calreadings.txt");
  input.empivot = ReadEmPivot(file_root + "-empivot.txt");
  input.optpivot = ReadOptPivot(file_root + "-optpivot.txt");
  const CalBody& body = input.calbody;
  const CalFrame& cal = input.calreadings.front();
  const std::string calreadings = file_root + "-calreadings.txt";
  CheckCount(calreadings, "N_D", body.em_base_optical.size(),
             cal.em_base_optical.size());
  CheckCount(calreadings, "N_A", body.object_optical.size(),
             cal.object_optical.size());
  CheckCount(calreadings, "N_C", body.object_em.size(), cal.object_em.size());
  CheckCount(file_root + "-optpivot.txt", "N_D", body.em_base_optical.size(),
             input.optpivot.front().em_base_optical.size());
  return input;
}

}  // namespace ciscal
