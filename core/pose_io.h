#ifndef CISCAL_CORE_POSE_IO_H_
#define CISCAL_CORE_POSE_IO_H_

#include <string>
#include <vector>

#include "core/point_cloud.h"

namespace ciscal {

// Readers and writers of tool pose recordings as trackers and their software
// write them. Readers throw InputError with "file:line: what was expected",
// as the PA1 readers do; writers write the whole file or nothing.

enum class PoseFormat {
  kAuto,      // chosen from the path, see DetectPoseFormat
  kMatrices,  // 4x4 homogeneous matrices as text, a file or a folder of files
  kPlus,      // PLUS toolkit sequence header (.mha, .igs.mha, .nrrd)
  kCsv,       // CSV with Tx, Ty, Tz, Q0, Qx, Qy, Qz columns (NDI export)
};

// "auto", "matrices", "plus" or "csv"; throws InputError listing them for
// any other name.
PoseFormat ParsePoseFormat(const std::string& name);
const char* PoseFormatName(PoseFormat format);

// A folder -> kMatrices; a name ending in .mha or .nrrd -> kPlus; .csv ->
// kCsv (case-insensitive); anything else -> kMatrices.
PoseFormat DetectPoseFormat(const std::string& path);

// Rigidity tolerance of every reader: the largest |(R^T R - I)_ij| of a
// matrix's rotation part, the largest deviation of its last row from
// 0 0 0 1, and the deviation of a quaternion's norm from 1. Entries printed
// with 4 decimals (NDI's quaternion precision) are off by 5e-5 each, about
// 2e-4 in R^T R, well inside; a scale or shear large enough to matter is
// not (1e-3 moves a tip 150 mm from the markers by 0.15 mm at most). The
// accepted rotation is replaced by the nearest exact one (SVD), a
// quaternion is normalised.
inline constexpr double kRigidTolerance = 1e-3;

// Decimals the writers print; tests derive their tolerances from these.
inline constexpr int kMatrixDecimals = 9;  // matrices and PLUS, every entry
inline constexpr int kCsvTranslationDecimals = 4;  // mm
inline constexpr int kCsvQuaternionDecimals = 6;

// A frame that a reader left out, and why.
struct SkippedFrame {
  int frame_index = 0;
  std::string reason;  // e.g. "TransformStatus MISSING", "State Missing"
};

struct PoseRecording {
  std::string source;                         // the file or folder read
  PoseFormat format = PoseFormat::kMatrices;  // the format read, never kAuto
  std::string transform_name;  // PLUS: the transform read, e.g. StylusToRef
  std::vector<Rigid3> poses;   // tool to tracker (or reference), mm
  // For each pose, its frame in the source: the matrix's position (0-based,
  // over the sorted files of a folder), PLUS's Seq_FrameNNNN number, or the
  // CSV data row (0-based, header excluded).
  std::vector<int> frame_indices;
  std::vector<SkippedFrame> skipped;  // ascending frame index
  // One per pose when the source has a tracking error (CSV "Error" or
  // "RMS Error" column), empty otherwise.
  std::vector<double> tracking_error_mm;
};

// Frames 0..n-1, nothing skipped.
PoseRecording MakePoseRecording(const std::vector<Rigid3>& poses);

// e.g. "3 of 20 frames skipped: 2 TransformStatus MISSING, 1 TransformStatus
// INVALID"; empty when nothing was skipped.
std::string DescribeSkipped(const PoseRecording& recording);

struct PoseReadOptions {
  PoseFormat format = PoseFormat::kAuto;
  // PLUS: the transform to read, e.g. "StylusToReference" (a trailing
  // "Transform" is accepted). Empty reads the only one the file holds.
  std::string transform_name;
};

// Reads `path` in options.format (detected when kAuto).
PoseRecording ReadPoseRecording(const std::string& path,
                                const PoseReadOptions& options = {});

// One or more 4x4 matrices, each as 4 lines of 4 numbers or one line of 16
// (row-major), separated by white space; blank lines and '#' comments are
// ignored. A folder reads each of its regular files (hidden ones excepted)
// in name order, as scikit-surgery saves a tracking sequence.
PoseRecording ReadPoseMatrices(const std::string& path);

// Reads the text header of a PLUS sequence file (up to ElementDataFile in a
// MetaImage, up to the first blank line in a NRRD file); image data after it
// is not read. Frames whose <name>TransformStatus is not OK, or which lack
// the transform, are skipped and listed. A frame without a status field is
// used (older PLUS versions wrote none).
PoseRecording ReadPlusSequence(const std::string& path,
                               const std::string& transform_name);
// The same from header text already in memory; `source` names it in errors.
PoseRecording ParsePlusSequenceHeader(const std::string& source,
                                      const std::string& header,
                                      const std::string& transform_name);

// A header row naming Tx, Ty, Tz (mm) and Q0, Qx, Qy, Qz (unit quaternion,
// Q0 the scalar part) in any order and case; other columns are allowed and
// ignored, except an "Error" or "RMS Error" column (kept as the tracking
// error) and a "State" or "Status" column: a row whose state is Missing, or
// whose pose fields are all empty, is skipped.
PoseRecording ReadPoseCsv(const std::string& path);

// Writers. Skipped frames cannot be written as matrices (they are left
// out); PLUS writes them with an identity transform and status MISSING, CSV
// as rows with State Missing and empty pose fields.
void WritePoseMatrices(const std::string& path, const PoseRecording& recording);
// A header-only MetaImage (no image data, DimSize 0 0 N), as PLUS writes a
// tracking-only sequence; `transform_name` as "StylusToReference".
void WritePlusSequence(const std::string& path, const PoseRecording& recording,
                       const std::string& transform_name);
// Columns Frame, State, Q0, Qx, Qy, Qz, Tx, Ty, Tz and, when the recording
// has tracking errors, Error.
void WritePoseCsv(const std::string& path, const PoseRecording& recording);

}  // namespace ciscal

#endif  // CISCAL_CORE_POSE_IO_H_
