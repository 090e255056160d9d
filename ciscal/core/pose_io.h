#ifndef CISCAL_CORE_POSE_IO_H_
#define CISCAL_CORE_POSE_IO_H_

#include <string>
#include <utility>
#include <vector>

#include "ciscal/core/point_cloud.h"
#include "ciscal/core/text_reader.h"

namespace ciscal {

// Readers and writers of tool pose recordings as trackers and their software
// write them. Readers throw InputError with "file:line: what was expected",
// as the PA1 readers do; writers write the whole file or nothing.

enum class PoseFormat {
  kAuto,      // chosen from the path, see DetectPoseFormat
  kMatrices,  // 4x4 homogeneous matrices as text, a file or a folder of files
  kPlus,      // PLUS toolkit sequence header (.mha, .igs.mha, .nrrd)
  kCsv,       // CSV: NDI ToolTracker's export, or Tx..Qz columns (NDI Track)
};

struct PoseReadOptions;
struct PoseRecording;

// The one table of pose recording formats (PoseFormats(), in pose_io.cc):
// every name, help text, extension rule, error message and reader dispatch
// comes from it, so a new format is its reader plus one enum value and one
// row.
struct PoseFormatInfo {
  PoseFormat format;
  const char* name;         // --pose_format=NAME, PoseRecording's format
  const char* description;  // for help texts
  // Path endings DetectPoseFormat maps to it (lower case); "/" a folder,
  // "*" any path no other row claims.
  std::vector<std::string> endings;
  PoseRecording (*read)(const std::string& path,
                        const PoseReadOptions& options);
  bool reads_tools;  // files hold several tools, chosen by options.tool
};
const std::vector<PoseFormatInfo>& PoseFormats();
const PoseFormatInfo& FindPoseFormat(PoseFormat format);

// "auto" and the table's names, joined: "auto, matrices, plus or csv" by
// default, "auto|matrices|plus|csv" with separator "|" and no last word.
std::string PoseFormatNames(const std::string& separator = ", ",
                            const std::string& last = " or ");

// "auto" or a name of the table; throws InputError listing them for any
// other name.
PoseFormat ParsePoseFormat(const std::string& name);
const char* PoseFormatName(PoseFormat format);

// By the table's endings (case-insensitive): a folder -> kMatrices; .mha or
// .nrrd -> kPlus; .csv -> kCsv; anything else -> kMatrices.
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
  SkippedFrame(int index, std::string why, std::string id = "")
      : frame_index(index), reason(std::move(why)), frame_id(std::move(id)) {}
  int frame_index = 0;
  std::string reason;    // e.g. "TransformStatus MISSING", "State Missing"
  std::string frame_id;  // the user's id, as PoseRecording::frame_ids
};

struct PoseRecording {
  std::string source;                         // the file or folder read
  PoseFormat format = PoseFormat::kMatrices;  // the format read, never kAuto
  std::string transform_name;  // PLUS: the transform read, e.g. StylusToRef
  std::string tool_name;       // NDI ToolTracker: the tool read
  std::vector<Rigid3> poses;   // tool to tracker (or reference), mm
  // For each pose, its frame in the source: the matrix's position (0-based,
  // over the sorted files of a folder), PLUS's Seq_FrameNNNN number, or the
  // CSV data row (0-based, header excluded).
  std::vector<int> frame_indices;
  // For each pose, the frame as the user knows it: the file name without
  // its extension in a folder of matrices (with "#k" when a file holds
  // several), the matrix number (0-based) in one file, PLUS's frame number,
  // the CSV's "Frame" column (the data row when it has none).
  std::vector<std::string> frame_ids;
  // For each pose, when the source times every used frame: its time in
  // seconds, PLUS's Seq_FrameNNNN_Timestamp, or in a folder of matrices the
  // file name when every name is a time in nanoseconds since the Unix epoch
  // (19 digits, increasing; scikit-surgery names saved matrices so). Empty
  // otherwise (igtl_replay streams such a recording at --rate_hz).
  std::vector<double> timestamps_s;
  std::vector<SkippedFrame> skipped;  // ascending frame index
  // One per pose when the source has a tracking error (CSV "Error" or
  // "RMS Error" column), empty otherwise.
  std::vector<double> tracking_error_mm;
  // NDI ToolTracker: the tool's markers as the tracker measured them (3xM,
  // tracker frame, mm; marker = R(q) m + T), for the joint marker model, in
  // every used frame whose M markers were all seen (M that of the first used
  // frame); marker_poses[i] is the pose markers[i] belongs to. A frame with
  // a marker missing keeps its pose (`notes` says how many lack one). Empty
  // when the file has no markers.
  std::vector<PointCloud> markers;
  std::vector<int> marker_poses;
  // What the user should know about how the poses were obtained: the chain
  // a PLUS transform was composed from, placeholders left out, missing
  // status fields, unusable marker columns.
  std::vector<std::string> notes;
};

// Frames 0..n-1, nothing skipped.
PoseRecording MakePoseRecording(const std::vector<Rigid3>& poses);

// e.g. "3 of 20 frames skipped: 2 TransformStatus MISSING, 1 TransformStatus
// INVALID"; empty when nothing was skipped.
std::string DescribeSkipped(const PoseRecording& recording);

struct PoseReadOptions {
  PoseFormat format = PoseFormat::kAuto;
  // PLUS: the transform to read, e.g. "StylusToReference" (a trailing
  // "Transform" is accepted). Empty reads the only one the file holds. A
  // transform the file does not hold is composed from those it does, as
  // PLUS's transform repository does (ciscal/core/transform_repository.h).
  std::string transform_name;
  // NDI ToolTracker CSV: the tool to read, a case-insensitive substring of
  // its name ("Port 2: NDI 8700338  s/n:34800042" matches "Port 2",
  // "8700338" or "34800042"). Empty reads the only tool of the file.
  std::string tool;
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
// is not read. Lines end at LF, CRLF or a lone CR. A header that does not
// end within the first `max_header_bytes` is refused, never cut. Frames
// whose <name>TransformStatus is not OK, or which lack the transform, are
// skipped and listed; so is an exact identity matrix, the placeholder PLUS
// writes for a frame it has no pose for. A frame without a status field is
// used (older PLUS versions wrote none), with a note saying so.
PoseRecording ReadPlusSequence(
    const std::string& path, const std::string& transform_name,
    long long max_header_bytes = TextReader::kMaxFileBytes);
// The same from header text already in memory; `source` names it in errors.
// `cut` says that the file goes on after `header`: a header without its end
// (ElementDataFile, or NRRD's blank line) is then refused.
PoseRecording ParsePlusSequenceHeader(const std::string& source,
                                      const std::string& header,
                                      const std::string& transform_name,
                                      bool cut = false);

// A file whose first header field is "Tools" is NDI ToolTracker's export,
// read by ReadNdiToolTrackerCsv (ciscal/core/ndi_tooltracker_csv.h) with
// `tool`. Otherwise, as NDI Track and scripts write it: a header row naming Tx,
// Ty, Tz (mm) and Q0, Qx, Qy, Qz (unit quaternion, Q0 the scalar part) in any
// order and case; other columns are allowed and ignored, except "Frame"
// (the frame ids), "Error" or "RMS Error" (the tracking error) and "State"
// or "Status": a row is used when its state is OK, empty or "Partially Out
// of Volume" (NDI still measures the pose) and skipped otherwise; a row
// whose pose fields are all empty, or whose pose is exactly the identity
// (q = 1 0 0 0, T = 0: a placeholder), is skipped too.
PoseRecording ReadPoseCsv(const std::string& path,
                          const std::string& tool = "");

// Writers. Skipped frames cannot be written as matrices (they are left
// out); PLUS writes them with an identity transform and status MISSING, CSV
// as rows with State Missing and empty pose fields.
void WritePoseMatrices(const std::string& path, const PoseRecording& recording);
// A header-only MetaImage (no image data, DimSize 0 0 N), as PLUS writes a
// tracking-only sequence; `transform_name` as "StylusToReference". A
// recording with timestamps_s writes each used frame's Timestamp.
void WritePlusSequence(const std::string& path, const PoseRecording& recording,
                       const std::string& transform_name);
// Columns Frame, State, Q0, Qx, Qy, Qz, Tx, Ty, Tz and, when the recording
// has tracking errors, Error.
void WritePoseCsv(const std::string& path, const PoseRecording& recording);
// What the writers above write (for OutputFiles, several files all or none).
std::string PoseMatricesText(const PoseRecording& recording);
std::string PlusSequenceText(const PoseRecording& recording,
                             const std::string& transform_name);
std::string PoseCsvText(const PoseRecording& recording);

}  // namespace ciscal

#endif  // CISCAL_CORE_POSE_IO_H_
