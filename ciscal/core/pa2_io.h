#ifndef CISCAL_CORE_PA2_IO_H_
#define CISCAL_CORE_PA2_IO_H_

#include <optional>
#include <string>
#include <vector>

#include "ciscal/core/point_cloud.h"

namespace ciscal {

// The file kinds PA2 adds to PA1's (spec: shared/docs/pa2-formats.md), read
// and written with the same strictness (ciscal/core/course_io.h).

// <root>-ct-fiducials.txt: "N_B, NAME"; the fiducials b_j, CT coordinates.
PointCloud ReadCtFiducials(const std::string& path);
void WriteCtFiducials(const std::string& path, const PointCloud& fiducials);

// <root>-em-fiducialss.txt (sic): "N_G, N_B, NAME"; frame j holds the EM
// probe's markers G_j, EM tracker coordinates, with the tip on fiducial j.
std::vector<PointCloud> ReadEmFiducials(const std::string& path);
void WriteEmFiducials(const std::string& path,
                      const std::vector<PointCloud>& frames);

// <root>-EM-nav.txt: "N_G, N_frames, NAME"; the probe's markers per
// navigation frame.
std::vector<PointCloud> ReadEmNav(const std::string& path);
void WriteEmNav(const std::string& path, const std::vector<PointCloud>& frames);

// <root>-output2.txt: "N_frames, NAME"; the probe tip in CT coordinates per
// navigation frame.
PointCloud ReadOutput2(const std::string& path);
void WriteOutput2(const std::string& path, const PointCloud& tips_in_ct);
// What WriteOutput2 writes (for WriteFilesTogether).
std::string Output2Text(const std::string& path, const PointCloud& tips_in_ct);

// One navigation frame of <root>-auxilliary2.txt.
struct NavTruth {
  Vec3 tip_in_em = Vec3::Zero();  // "k WRT world": true, EM tracker coords
  Vec3 tip_in_ct = Vec3::Zero();  // "k WRT CT": true, CT coordinates
  std::optional<Vec3> course_tip_in_ct;  // "k Est WRT CT": the course's
};

// <root>-auxilliary2.txt, the generator's free text: the course's estimated
// registration ("Estimated Registration", CT -> EM: x_em = R x_ct + P, the
// lines R*x, R*y, R*z being R's columns), its error against the truth
// ("RegistrationError FregInv*EstFreg"), and per navigation frame "k LABEL:
// x, y, z" lines. Every frame 0..n-1 needs its "WRT world" and "WRT CT"
// lines; other lines are free text.
struct Auxiliary2 {
  std::optional<Rigid3> course_ct_to_em;
  std::optional<Rigid3> course_registration_error;
  std::vector<NavTruth> nav;
};

Auxiliary2 ReadAuxiliary2(const std::string& path);
void WriteAuxiliary2(const std::string& path, const Auxiliary2& auxiliary);

}  // namespace ciscal

#endif  // CISCAL_CORE_PA2_IO_H_
