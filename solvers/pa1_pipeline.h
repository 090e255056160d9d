#ifndef CISCAL_SOLVERS_PA1_PIPELINE_H_
#define CISCAL_SOLVERS_PA1_PIPELINE_H_

#include <string>
#include <vector>

#include "core/pa1_io.h"
#include "solvers/pivot_algebraic.h"
#include "solvers/registration.h"

namespace ciscal {

// The four input files of a PA1 data set.
struct Pa1Input {
  CalBody calbody;
  std::vector<CalFrame> calreadings;
  EmPivot empivot;
  std::vector<OptFrame> optpivot;
};

// Reads <root>-calbody.txt, -calreadings.txt, -empivot.txt, -optpivot.txt
// and checks that their marker counts agree.
Pa1Input ReadPa1Input(const std::string& file_root);

// Distortion calibration: per frame, C_expected = F_D^-1 F_A c_i with F_D
// registering d onto D and F_A registering a onto A.
std::vector<PointCloud> ComputeCExpected(const CalBody& calbody,
                                         const std::vector<CalFrame>& frames,
                                         RegistrationMethod method);

// The optical probe's markers H_j mapped into EM base coordinates with
// F_D[k]^-1, F_D[k] registering the calbody's d onto that frame's D.
std::vector<PointCloud> OpticalProbeInEmBase(
    const CalBody& calbody, const std::vector<OptFrame>& frames,
    RegistrationMethod method);

// Per-frame poses from the markers, then the algebraic pivot.
PivotResult CalibrateMarkerPivot(const std::vector<PointCloud>& frames,
                                 RegistrationMethod method,
                                 const PivotOptions& options = {});

struct Pa1Result {
  Output1 output;
  PivotResult em_pivot;   // EM tracker coordinates
  PivotResult opt_pivot;  // EM base coordinates
};

Pa1Result RunPa1(const Pa1Input& input, RegistrationMethod method,
                 const PivotOptions& options = {});

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_PA1_PIPELINE_H_
