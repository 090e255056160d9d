#include "ciscal/solvers/pivot/pivot_uncertainty_types.h"

#include <cmath>
#include <string>
#include <vector>

#include "ciscal/core/error.h"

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
  if (!(model.accuracy_mm >= 0.0) || !std::isfinite(model.accuracy_mm)) {
    throw InputError("tracker accuracy must be a finite number >= 0 mm");
  }
  if (!(model.correlation_length_mm > 0.0) ||
      !std::isfinite(model.correlation_length_mm)) {
    throw InputError("tracker error correlation length must be > 0 mm");
  }
  if (model.num_modes < 1) {
    throw InputError("tracker error model needs at least 1 mode");
  }
}

}  // namespace ciscal
