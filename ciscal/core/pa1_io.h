#ifndef CISCAL_CORE_PA1_IO_H_
#define CISCAL_CORE_PA1_IO_H_

#include <optional>
#include <string>
#include <vector>

#include "ciscal/core/course_io.h"
#include "ciscal/core/point_cloud.h"

namespace ciscal {

// The PA1 file kinds (spec: shared/docs/pa1-formats.md). The spec's letters
// are given beside each member. Readers throw InputError naming the file and
// line; writers write the whole file or nothing (temporary file + rename).

// <root>-calbody.txt: "N_D, N_A, N_C, NAME".
struct CalBody {
  PointCloud em_base_optical;  // d_i, EM base coordinates
  PointCloud object_optical;   // a_i, calibration object coordinates
  PointCloud object_em;        // c_i, calibration object coordinates
};

// One frame of <root>-calreadings.txt, all in tracker coordinates.
struct CalFrame {
  PointCloud em_base_optical;  // D_i, optical tracker
  PointCloud object_optical;   // A_i, optical tracker
  PointCloud object_em;        // C_i, EM tracker
};

// <root>-empivot.txt: "N_G, N_frames, NAME"; per frame the probe's G_j.
struct EmPivot {
  std::vector<PointCloud> frames;
};

// One frame of <root>-optpivot.txt ("N_D, N_H, N_frames, NAME").
struct OptFrame {
  PointCloud em_base_optical;  // D_i, optical tracker
  PointCloud probe_optical;    // H_j, optical tracker
};

// <root>-output1.txt: "N_C, N_frames, NAME".
struct Output1 {
  Vec3 em_post = Vec3::Zero();   // EM tracker coordinates
  Vec3 opt_post = Vec3::Zero();  // EM base coordinates
  std::vector<PointCloud> c_expected;
};

// The post positions of <root>-auxilliary1.txt (the generator's free text).
struct Auxiliary {
  std::optional<Vec3> em_post_actual;
  std::optional<Vec3> em_post_estimated;
  std::optional<Vec3> opt_post_actual;
  std::optional<Vec3> opt_post_estimated;
};

CalBody ReadCalBody(const std::string& path);
std::vector<CalFrame> ReadCalReadings(const std::string& path);
EmPivot ReadEmPivot(const std::string& path);
std::vector<OptFrame> ReadOptPivot(const std::string& path);
Output1 ReadOutput1(const std::string& path);
Auxiliary ReadAuxiliary(const std::string& path);

// Each writes the file's base name into its header, as the course files do,
// and writes the whole file or nothing (WriteFileAtomically).
void WriteCalBody(const std::string& path, const CalBody& body);
void WriteCalReadings(const std::string& path,
                      const std::vector<CalFrame>& frames);
void WriteEmPivot(const std::string& path, const EmPivot& pivot);
void WriteOptPivot(const std::string& path,
                   const std::vector<OptFrame>& frames);
void WriteOutput1(const std::string& path, const Output1& output);
// What WriteOutput1 writes (for WriteFilesTogether).
std::string Output1Text(const std::string& path, const Output1& output);
void WriteAuxiliary(const std::string& path, const Auxiliary& auxiliary);
// What the other writers write (for OutputFiles, a data set all or none;
// an empivot is PointFramesText of its frames, ciscal/core/course_io.h).
std::string CalBodyText(const std::string& path, const CalBody& body);
std::string CalReadingsText(const std::string& path,
                            const std::vector<CalFrame>& frames);
std::string OptPivotText(const std::string& path,
                         const std::vector<OptFrame>& frames);
std::string AuxiliaryText(const std::string& path, const Auxiliary& auxiliary);

}  // namespace ciscal

#endif  // CISCAL_CORE_PA1_IO_H_
