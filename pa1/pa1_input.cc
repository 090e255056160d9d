#include "pa1/pa1_input.h"

#include "core/error.h"

namespace ciscal {
namespace {

// `file`'s header count `field` must equal the calbody's.
void CheckCount(const std::string& file, const std::string& field, int expected,
                int found) {
  if (expected != found) {
    throw InputError(file + ":1: inconsistent data set: " + field + " is " +
                     std::to_string(found) + " but the calbody's is " +
                     std::to_string(expected) + "; they must agree");
  }
}

}  // namespace

Pa1Input ReadPa1Input(const std::string& file_root) {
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
