#include "ciscal/solvers/pivot/pivot_uncertainty_types.h"

#include <cmath>
#include <string>
#include <vector>

#include "ciscal/core/error.h"
#include "ciscal/core/string_util.h"

namespace ciscal {
namespace {

struct NamedTracker {
  const char* name;
  double accuracy_mm;
};

constexpr NamedTracker kTrackers[] = {
    {"none", 0.0},
    {"polaris_vicra", 0.25},
    {"polaris_spectra", 0.25},
    {"polaris_vega", 0.12},
};

}  // namespace

const std::vector<std::string>& TrackerNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> result;
    for (const NamedTracker& t : kTrackers) result.push_back(t.name);
    return result;
  }();
  return names;
}

double TrackerAccuracyMm(const std::string& tracker) {
  for (const NamedTracker& t : kTrackers) {
    if (tracker == t.name) return t.accuracy_mm;
  }
  std::string valid;
  for (const std::string& name : TrackerNames()) {
    valid += (valid.empty() ? "" : ", ") + name;
  }
  throw InputError("unknown tracker '" + tracker +
                   "'; valid trackers: " + valid);
}

void ValidateTrackerErrorModel(const TrackerErrorModel& model) {
  // Beyond these the field's modes overflow: a tracker is not 10 cm off, and
  // its error does not vary over less than a millimetre.
  if (!(model.accuracy_mm >= 0.0 && model.accuracy_mm <= 100.0)) {
    throw InputError("tracker accuracy must be between 0 and 100 mm, got " +
                     StringPrintf("%g", model.accuracy_mm));
  }
  if (!(model.correlation_length_mm >= 1.0 &&
        model.correlation_length_mm <= 1e6)) {
    throw InputError(
        "tracker error correlation length must be between 1 and 1e6 mm, "
        "got " +
        StringPrintf("%g", model.correlation_length_mm));
  }
  if (model.num_modes < 1) {
    throw InputError("tracker error model needs at least 1 mode");
  }
}

}  // namespace ciscal
