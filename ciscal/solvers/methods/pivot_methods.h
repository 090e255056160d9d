#ifndef CISCAL_SOLVERS_PIVOT_METHODS_H_
#define CISCAL_SOLVERS_PIVOT_METHODS_H_

#include <string>
#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/solvers/pivot/pivot_data.h"
#include "ciscal/solvers/pivot/pivot_types.h"

namespace ciscal {

// The one table of pivot calibration methods. Every app, report and
// benchmark lists, selects, labels and runs methods through it, so a new
// method is its own header/source pair plus one line of kPivotMethods in
// pivot_methods.cc (docs/architecture.md, "Pivot methods").

// What a method reads.
enum class PivotInputKind {
  kPoses,    // per-frame poses F_k: a pose recording, or poses from markers
  kMarkers,  // the raw marker frames G_kj (not available for a pose recording)
};

// How a method is run: from validated options to an estimate. It may leave
// PivotEstimate::geometry and ::poses empty; they are then filled from the
// data's probe poses. Throws InputError when it refuses the data.
using PivotMethodFunction = PivotEstimate (*)(
    const PivotData& data, const PivotCalibrationOptions& options);

struct PivotMethodInfo {
  // Selects it: pivot_app --method=ID (--method=horn and --method=ceres
  // --model=ID are kept for the first three), compare_app --methods, JSON
  // "model".
  const char* id;
  // The pivot_app --method value reported for it ("method" in its text and
  // JSON), and compare_app's row name (methods that take a loss get
  // " <loss>" appended); {registration} becomes "horn" or "svd".
  const char* label;
  const char* row_name;
  // One line for people; {Registration} becomes "Horn" or "SVD", {loss} the
  // loss name.
  const char* description;
  PivotInputKind needs;
  bool takes_loss;  // refines with options.refine.loss
  // The benchmarks' name (bench/results CSVs; "<name>_<loss>" for methods
  // that take a loss) and loss scale (mm, in the method's residual).
  const char* bench_name;
  double bench_loss_scale_mm;
  PivotMethodFunction run;
};

// Every method, in the table's order.
const std::vector<PivotMethodInfo>& PivotMethods();

// The method with this id; throws InputError listing the ids otherwise.
const PivotMethodInfo& FindPivotMethod(const std::string& id);

// The label, row name and description with the placeholders filled in.
std::string PivotMethodLabel(const PivotMethodInfo& method,
                             const PivotCalibrationOptions& options);
std::string PivotMethodRowName(const PivotMethodInfo& method,
                               const PivotCalibrationOptions& options);
std::string DescribePivotMethod(const PivotMethodInfo& method,
                                const PivotCalibrationOptions& options);

// Runs `method` on raw marker frames: validates the options, estimates the
// per-frame poses (EstimateProbePoses by options.registration), runs it.
// Throws InputError on bad options or data the method refuses.
PivotEstimate EstimatePivot(const PivotMethodInfo& method,
                            const std::vector<PointCloud>& frames,
                            const PivotCalibrationOptions& options = {});

// Runs `method` on per-frame poses (a pose recording). A method that needs
// the markers throws InputError.
PivotEstimate EstimatePivotFromPoses(
    const PivotMethodInfo& method, const std::vector<Rigid3>& poses,
    const PivotCalibrationOptions& options = {});

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_PIVOT_METHODS_H_
