#ifndef CISCAL_SOLVERS_REGISTRATION_ERROR_THEORY_H_
#define CISCAL_SOLVERS_REGISTRATION_ERROR_THEORY_H_

#include "ciscal/core/point_cloud.h"

namespace ciscal {

// Fitzpatrick's first-order predictions of point-based registration error
// under isotropic, independent fiducial localisation error (FLE) of RMS
// `fle_rms_mm` (= sqrt(3) sigma for sigma per axis).
// J. M. Fitzpatrick, J. B. West, C. R. Maurer, "Predicting error in
// rigid-body point-based registration", IEEE TMI 17(5), 1998.

// RMS fiducial registration error: <FRE^2> = (1 - 2/N) <FLE^2>.
double PredictedFreRms(int num_fiducials, double fle_rms_mm);

// RMS target registration error at `target` (model coordinates):
//   <TRE^2> = <FLE^2>/N (1 + 1/3 sum_k d_k^2 / f_k^2),
// d_k the target's distance from principal axis k of the fiducials, f_k the
// fiducials' RMS distance from that axis.
double PredictedTreRms(const PointCloud& fiducials, const Vec3& target,
                       double fle_rms_mm);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_REGISTRATION_ERROR_THEORY_H_
