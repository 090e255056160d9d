#ifndef CISCAL_APPS_PIVOT_INPUT_H_
#define CISCAL_APPS_PIVOT_INPUT_H_

#include <optional>
#include <string>
#include <vector>

#include "core/point_cloud.h"
#include "solvers/pivot_estimate.h"
#include "solvers/registration.h"

namespace ciscal {

// A pivot recording as the apps take it: the probe's markers per frame, in
// the coordinates the post is reported in.
struct PivotInput {
  std::string label;   // "EM probe" or "optical probe"
  std::string source;  // the file(s) it came from
  std::vector<PointCloud> frames;
  std::optional<Vec3> true_post;  // from an auxiliary file, when known
};

// The recording named by the shared flags --empivot, or --optpivot with
// --calbody (optical markers mapped into EM base coordinates). Throws
// InputError when neither or both are given.
PivotInput PivotInputFromFlags(RegistrationMethod registration);

// Both recordings of a PA1 file root, with the auxiliary file's true posts
// when <root>-auxilliary1.txt exists.
std::vector<PivotInput> PivotInputsFromFileRoot(
    const std::string& root, RegistrationMethod registration);

// The refinement and pivot options of the shared flags --loss, --loss_scale,
// --loss_scale2, --noise_sigma, --max_iterations, --min_rotation_deg.
RefineOptions RefineOptionsFromFlags();
PivotOptions PivotOptionsFromFlags();
RegistrationMethod RegistrationFromFlags();

}  // namespace ciscal

#endif  // CISCAL_APPS_PIVOT_INPUT_H_
