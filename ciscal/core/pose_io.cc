#include "ciscal/core/pose_io.h"

#include <glog/logging.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "ciscal/core/error.h"
#include "ciscal/core/file_util.h"
#include "ciscal/core/ndi_tooltracker_csv.h"
#include "ciscal/core/pa1_io.h"
#include "ciscal/core/pose_io_internal.h"
#include "ciscal/core/string_util.h"
#include "ciscal/core/text_reader.h"
#include "ciscal/core/transform_repository.h"

namespace ciscal {
namespace {

using pose_io_internal::AddPose;
using pose_io_internal::EndsWith;
using pose_io_internal::IsIdentityPlaceholder;
using pose_io_internal::Lower;
using pose_io_internal::PoseFromQuaternion;
using pose_io_internal::SplitCsv;
using pose_io_internal::ToRigid;

constexpr char kCsvPoseColumns[][3] = {"Tx", "Ty", "Tz", "Q0",
                                       "Qx", "Qy", "Qz"};

// Parses the white-space separated numbers of `text` into *values; returns
// an error message (empty on success) naming `what`. A matrix has at most 16
// numbers on a line: beyond that they are counted, not kept, so that a line
// of a hundred million numbers costs no more than the line.
std::string ParseNumbers(const std::string& text, const std::string& what,
                         std::vector<double>* values) {
  constexpr size_t kMaxNumbers = 16;
  values->clear();
  std::istringstream tokens(text);
  std::string token;
  size_t count = 0;
  while (tokens >> token) {
    if (++count > kMaxNumbers) continue;
    double value = 0.0;
    if (!ParseFiniteDouble(token, &value)) {
      return "expected a finite number (" + what + "), found " +
             QuoteForMessage(token, 40);
    }
    values->push_back(value);
  }
  if (count > kMaxNumbers) {
    return "expected at most 16 numbers (" + what + "), found " +
           std::to_string(count);
  }
  return "";
}

Eigen::Matrix4d FromValues(const std::vector<double>& values) {
  CHECK_EQ(values.size(), 16u);
  return Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(
      values.data());
}

std::string FormatMatrixRow(const Eigen::Matrix4d& m, int row) {
  std::string text;
  for (int col = 0; col < 4; ++col) {
    char buffer[48];
    std::snprintf(buffer, sizeof(buffer), "%s%.*f", col == 0 ? "" : " ",
                  kMatrixDecimals, m(row, col));
    text += buffer;
  }
  return text;
}

// ---- matrices -------------------------------------------------------------

// Appends the matrices of one file, numbering them on from *next_frame.
// `stem` names the file's frames in a folder (empty for a single file:
// frames are then named by their number).
void ReadMatrixFile(const std::string& path, const std::string& stem,
                    int* next_frame, PoseRecording* recording) {
  TextReader reader(path);
  Eigen::Matrix4d m;
  int row = 0;
  std::vector<std::pair<Rigid3, bool>> matrices;  // pose, placeholder
  std::string line;
  std::vector<double> values;
  while (reader.NextLine(&line)) {
    const std::string data = line.substr(0, line.find('#'));
    const std::string matrix_name =
        "matrix " + std::to_string(matrices.size() + 1) + " of the file";
    const std::string problem = ParseNumbers(
        data, "row " + std::to_string(row + 1) + " of " + matrix_name, &values);
    if (!problem.empty()) reader.Fail(problem);
    if (values.empty()) continue;
    if (row == 0 && values.size() == 16) {
      m = FromValues(values);
      row = 4;
    } else if (values.size() == 4) {
      m.row(row++) =
          Eigen::RowVector4d(values[0], values[1], values[2], values[3]);
    } else {
      reader.Fail("expected 4 numbers (row " + std::to_string(row + 1) +
                  " of " + matrix_name + ")" +
                  (row == 0 ? " or 16 (a whole matrix, row-major)" : "") +
                  ", found " + std::to_string(values.size()));
    }
    if (row < 4) continue;
    Rigid3 pose;
    const std::string rigid_problem = ToRigid(m, &pose);
    if (!rigid_problem.empty()) {
      reader.Fail(matrix_name + " (ending here) is " + rigid_problem);
    }
    matrices.emplace_back(pose, IsIdentityPlaceholder(m));
    row = 0;
  }
  if (row != 0) {
    reader.Fail("matrix " + std::to_string(matrices.size() + 1) +
                " ends after " + std::to_string(row) +
                " of its 4 rows (truncated?); expected 4 rows of 4 numbers");
  }
  if (matrices.empty()) {
    reader.Fail("no matrix in the file; expected 4 rows of 4 numbers");
  }
  for (size_t k = 0; k < matrices.size(); ++k) {
    const int frame = (*next_frame)++;
    const std::string id =
        stem.empty()
            ? std::to_string(frame)
            : stem + (matrices.size() == 1 ? "" : "#" + std::to_string(k + 1));
    if (matrices[k].second) {
      recording->skipped.push_back({frame, "identity placeholder", id});
    } else {
      AddPose(matrices[k].first, frame, id, recording);
    }
  }
}

// The times that scikit-surgery's file names give: every name (a used
// frame's id) a time in nanoseconds since the Unix epoch, 19 digits (2001 to
// 2286), increasing. Empty when any name is not.
std::vector<double> TimesFromFileNames(const std::vector<std::string>& ids) {
  std::vector<double> times;
  uint64_t previous = 0;
  for (const std::string& id : ids) {
    uint64_t ns = 0;
    if (id.size() != 19 || !ParseUnsignedInteger(id, &ns) || ns <= previous) {
      return {};
    }
    previous = ns;
    // Whole seconds apart: a double keeps the nanoseconds of the fraction.
    times.push_back(static_cast<double>(ns / 1000000000) +
                    static_cast<double>(ns % 1000000000) * 1e-9);
  }
  return times;
}

bool IsBlankLine(const std::string& line) {
  return line.find_first_not_of(" \t\r\n\v\f") == std::string::npos;
}

// `line` (one line, no line end) without leading and trailing white space.
std::string TrimLine(const std::string& line) {
  return SplitAndTrim(line, '\n')[0];
}

// ---- PLUS -----------------------------------------------------------------

struct PlusField {
  std::string value;
  long long line = 0;
};
// Per transform name, per frame number.
using PlusFields = std::map<std::string, std::map<int, PlusField>>;

[[noreturn]] void FailAt(const std::string& source, long long line,
                         const std::string& message) {
  throw InputError(source + ":" + std::to_string(line) + ": " + message);
}

// The names of the transforms the file holds (in a Transform or a
// TransformStatus field).
std::vector<std::string> TransformNames(const PlusFields& transforms,
                                        const PlusFields& statuses) {
  std::set<std::string> unique;
  for (const auto& entry : transforms) unique.insert(entry.first);
  for (const auto& entry : statuses) unique.insert(entry.first);
  return std::vector<std::string>(unique.begin(), unique.end());
}

// The chain of stored transforms that gives the requested one: the stored
// transform itself, or a composition (ciscal/core/transform_repository.h). Sets
// *name to the requested name without a trailing "Transform".
std::vector<TransformStep> ChooseTransform(
    const std::string& source, const std::vector<std::string>& names,
    const std::string& requested, std::string* name) {
  if (names.empty()) {
    throw InputError(source +
                     ": no Seq_FrameNNNN_<From>To<To>Transform field; "
                     "expected a PLUS tracked-frame sequence");
  }
  *name = requested;
  if (EndsWith(*name, "Transform")) name->resize(name->size() - 9);
  if (name->empty()) {
    if (names.size() == 1) {
      *name = names[0];
      return {{names[0], false}};
    }
    throw InputError(source + ": the file holds " +
                     std::to_string(names.size()) + " transforms (" +
                     Join(names) + "); choose one (--transform=NAME)");
  }
  if (std::find(names.begin(), names.end(), *name) != names.end()) {
    return {{*name, false}};
  }
  std::string from, to;
  std::vector<TransformStep> chain;
  if (SplitTransformName(*name, &from, &to)) {
    chain = FindTransformChain(names, from, to);
  }
  if (chain.empty()) {
    throw InputError(
        source + ": no transform named " + QuoteForMessage(requested) +
        "; the file holds " + Join(names) +
        (from.empty()
             ? " (and the name is not <From>To<To>)"
             : ", and no chain of them leads from " + from + " to " + to));
  }
  return chain;
}

// ---- CSV ------------------------------------------------------------------

// More header columns than this is no tracker export.
constexpr size_t kMaxCsvColumns = 10000;

// Column positions the CSV reader uses; -1 when absent.
struct CsvColumns {
  int pose[7] = {-1, -1, -1, -1, -1, -1, -1};  // kCsvPoseColumns order
  int error = -1;
  int state = -1;
  int frame = -1;
  std::string state_name;  // as the header spells it
  int needed = 0;          // fields a row must have
};

CsvColumns FindCsvColumns(const std::vector<std::string>& header,
                          TextReader* reader) {
  CsvColumns columns;
  const auto assign = [&](int* slot, int index) {
    if (*slot >= 0) {
      reader->Fail("column " + QuoteForMessage(header[index]) +
                   " appears twice (columns " + std::to_string(*slot + 1) +
                   " and " + std::to_string(index + 1) +
                   "); expected one tool per file");
    }
    *slot = index;
    columns.needed = std::max(columns.needed, index + 1);
  };
  for (int i = 0; i < static_cast<int>(header.size()); ++i) {
    const std::string name = Lower(header[i]);
    for (int k = 0; k < 7; ++k) {
      if (name == Lower(kCsvPoseColumns[k])) assign(&columns.pose[k], i);
    }
    if (name == "error" || name == "rms error") assign(&columns.error, i);
    if (name == "frame") assign(&columns.frame, i);
    if (name == "state" || name == "status") {
      assign(&columns.state, i);
      columns.state_name = header[i];
    }
  }
  std::vector<std::string> missing;
  for (int k = 0; k < 7; ++k) {
    if (columns.pose[k] < 0) missing.push_back(kCsvPoseColumns[k]);
  }
  if (!missing.empty()) {
    reader->Fail("the header row has no column " + Join(missing) +
                 "; expected Tx, Ty, Tz, Q0, Qx, Qy, Qz (any order and case)");
  }
  return columns;
}

// One CSV data row: a pose (with its tracking error when the file has one),
// or the reason it is skipped.
struct CsvRow {
  std::string skip_reason;  // empty for a pose
  Rigid3 pose = Rigid3::Identity();
  double error_mm = 0.0;
};

CsvRow ParseCsvRow(const std::vector<std::string>& fields,
                   const std::vector<std::string>& header,
                   const CsvColumns& columns, const TextReader& reader) {
  CsvRow row;
  if (static_cast<int>(fields.size()) < columns.needed) {
    reader.Fail("expected at least " + std::to_string(columns.needed) +
                " comma-separated fields (up to column " +
                QuoteForMessage(header[columns.needed - 1]) + "), found " +
                std::to_string(fields.size()));
  }
  int num_empty = 0;
  for (int k = 0; k < 7; ++k) num_empty += fields[columns.pose[k]].empty();
  // NDI still measures a tool partly out of its volume; other states than
  // OK mean the pose fields hold no measurement.
  const std::string state =
      columns.state >= 0 ? Lower(fields[columns.state]) : "";
  if (!state.empty() && state != "ok" && state != "partially out of volume") {
    row.skip_reason = columns.state_name + " " + fields[columns.state];
    return row;
  }
  if (num_empty == 7) {
    row.skip_reason = "empty pose fields";
    return row;
  }
  double v[7];
  for (int k = 0; k < 7; ++k) {
    const std::string& field = fields[columns.pose[k]];
    if (!ParseFiniteDouble(field, &v[k])) {
      reader.Fail(std::string("expected a number in column ") +
                  kCsvPoseColumns[k] + ", found " +
                  (field.empty() ? "an empty field while other pose fields "
                                   "are filled"
                                 : QuoteForMessage(field, 40)));
    }
  }
  const std::string problem = PoseFromQuaternion(
      v[3], v[4], v[5], v[6], Vec3(v[0], v[1], v[2]), &row.pose);
  if (!problem.empty()) reader.Fail(problem);
  if (IsIdentityPlaceholder(row.pose.matrix())) {
    row.skip_reason = "identity placeholder";
    return row;
  }
  if (columns.error >= 0) {
    const std::string& field = fields[columns.error];
    if (!ParseFiniteDouble(field, &row.error_mm) || row.error_mm < 0.0) {
      reader.Fail("expected a non-negative number in column " +
                  QuoteForMessage(header[columns.error]) + ", found " +
                  QuoteForMessage(field, 40));
    }
  }
  return row;
}

// ---- writers --------------------------------------------------------------

// The recording's frames in order: for each frame index, the pose number or
// -1 for a skipped frame.
std::vector<std::pair<int, int>> FramesInOrder(const PoseRecording& recording) {
  CHECK_EQ(recording.poses.size(), recording.frame_indices.size());
  std::vector<std::pair<int, int>> frames;
  for (size_t i = 0; i < recording.poses.size(); ++i) {
    frames.emplace_back(recording.frame_indices[i], static_cast<int>(i));
  }
  for (const SkippedFrame& skipped : recording.skipped) {
    frames.emplace_back(skipped.frame_index, -1);
  }
  std::sort(frames.begin(), frames.end());
  return frames;
}

}  // namespace

const std::vector<PoseFormatInfo>& PoseFormats() {
  static const std::vector<PoseFormatInfo> kFormats = {
      {PoseFormat::kMatrices,
       "matrices",
       "4x4 homogeneous matrices as text: a file, or a folder of files",
       {"/", "*"},
       [](const std::string& path, const PoseReadOptions&) {
         return ReadPoseMatrices(path);
       },
       false},
      {PoseFormat::kPlus,
       "plus",
       "a PLUS toolkit sequence (.mha, .igs.mha, .nrrd; --transform)",
       {".mha", ".nrrd"},
       [](const std::string& path, const PoseReadOptions& options) {
         return ReadPlusSequence(path, options.transform_name);
       },
       false},
      {PoseFormat::kCsv,
       "csv",
       "CSV: NDI ToolTracker's export (--tool), or Tx..Qz columns",
       {".csv"},
       [](const std::string& path, const PoseReadOptions& options) {
         return ReadPoseCsv(path, options.tool);
       },
       true},
  };
  return kFormats;
}

const PoseFormatInfo& FindPoseFormat(PoseFormat format) {
  for (const PoseFormatInfo& info : PoseFormats()) {
    if (info.format == format) return info;
  }
  LOG(FATAL) << "no row of PoseFormats() for " << static_cast<int>(format);
}

std::string PoseFormatNames(const std::string& separator,
                            const std::string& last) {
  std::string names = "auto";
  const std::vector<PoseFormatInfo>& formats = PoseFormats();
  for (size_t i = 0; i < formats.size(); ++i) {
    names += (i + 1 == formats.size() && !last.empty() ? last : separator) +
             formats[i].name;
  }
  return names;
}

PoseFormat ParsePoseFormat(const std::string& name) {
  if (name == "auto") return PoseFormat::kAuto;
  for (const PoseFormatInfo& info : PoseFormats()) {
    if (name == info.name) return info.format;
  }
  throw InputError("unknown pose format " + QuoteForMessage(name) +
                   "; expected " + PoseFormatNames());
}

const char* PoseFormatName(PoseFormat format) {
  return format == PoseFormat::kAuto ? "auto" : FindPoseFormat(format).name;
}

PoseFormat DetectPoseFormat(const std::string& path) {
  std::error_code ignored;
  const bool folder = std::filesystem::is_directory(path, ignored);
  const std::string name = Lower(path);
  const PoseFormatInfo* fallback = nullptr;
  for (const PoseFormatInfo& info : PoseFormats()) {
    for (const std::string& ending : info.endings) {
      if (ending == "*") {
        fallback = &info;
      } else if (ending == "/" ? folder : !folder && EndsWith(name, ending)) {
        return info.format;
      }
    }
  }
  CHECK(fallback != nullptr) << "no row of PoseFormats() takes any path";
  return fallback->format;
}

PoseRecording MakePoseRecording(const std::vector<Rigid3>& poses) {
  PoseRecording recording;
  for (size_t i = 0; i < poses.size(); ++i) {
    AddPose(poses[i], static_cast<int>(i), std::to_string(i), &recording);
  }
  return recording;
}

std::string DescribeSkipped(const PoseRecording& recording) {
  if (recording.skipped.empty()) return "";
  std::map<std::string, int> counts;
  for (const SkippedFrame& frame : recording.skipped) ++counts[frame.reason];
  std::vector<std::string> parts;
  for (const auto& [reason, count] : counts) {
    parts.push_back(std::to_string(count) + " " + reason);
  }
  const size_t total = recording.poses.size() + recording.skipped.size();
  return std::to_string(recording.skipped.size()) + " of " +
         std::to_string(total) + " frames skipped: " + Join(parts);
}

PoseRecording ReadPoseRecording(const std::string& path,
                                const PoseReadOptions& options) {
  const PoseFormat format = options.format == PoseFormat::kAuto
                                ? DetectPoseFormat(path)
                                : options.format;
  const PoseFormatInfo& info = FindPoseFormat(format);
  if (!options.tool.empty() && !info.reads_tools) {
    throw InputError(path + ": a tool was chosen (" +
                     QuoteForMessage(options.tool) +
                     ") but only NDI ToolTracker CSV files hold several tools");
  }
  return info.read(path, options);
}

PoseRecording ReadPoseMatrices(const std::string& path) {
  PoseRecording recording;
  recording.source = path;
  recording.format = PoseFormat::kMatrices;
  std::error_code error;
  int next_frame = 0;
  if (!std::filesystem::is_directory(path, error)) {
    ReadMatrixFile(path, "", &next_frame, &recording);
    return recording;
  }
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(path, error)) {
    const std::string name = entry.path().filename().string();
    std::error_code unreadable;  // a broken link is no data file: skipped
    if (name[0] != '.' && entry.is_regular_file(unreadable)) {
      files.push_back(entry.path().string());
    }
  }
  if (error) {
    throw InputError(path + ": cannot list the folder: " + error.message());
  }
  if (files.empty()) {
    throw InputError(path +
                     ": the folder holds no file; expected files of 4x4 "
                     "matrices");
  }
  std::sort(files.begin(), files.end());
  for (const std::string& file : files) {
    ReadMatrixFile(file, std::filesystem::path(file).stem().string(),
                   &next_frame, &recording);
  }
  recording.timestamps_s = TimesFromFileNames(recording.frame_ids);
  return recording;
}

PoseRecording ReadPlusSequence(const std::string& path,
                               const std::string& transform_name,
                               long long max_header_bytes) {
  // The header is text; the image data after it may be anything.
  const std::string header =
      ReadFileBytes(path, "a PLUS sequence file", max_header_bytes,
                    /*keep_first=*/true);
  std::error_code ignored;
  const auto size = std::filesystem::file_size(path, ignored);
  const bool cut = !ignored && size > header.size();
  return ParsePlusSequenceHeader(path, header, transform_name, cut);
}

PoseRecording ParsePlusSequenceHeader(const std::string& source,
                                      const std::string& header,
                                      const std::string& transform_name,
                                      bool cut) {
  const bool nrrd = header.compare(0, 4, "NRRD") == 0;
  // A cut header ends inside a line: only the whole lines are parsed.
  const size_t parsed_size =
      cut ? header.find_last_of("\r\n") + 1 : header.size();
  PlusFields transforms, statuses;
  std::map<int, PlusField> timestamps;
  std::set<int> frames;
  long long line_number = 0;
  bool ended = false;  // at ElementDataFile, or NRRD's blank line
  // A UTF-8 byte order mark is not part of the first key.
  size_t pos = header.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  while (pos < parsed_size && !ended) {
    // A line ends at LF, CRLF or a lone CR, as in every ciscal reader.
    size_t end = header.find_first_of("\r\n", pos);
    if (end == std::string::npos) end = header.size();
    std::string line = header.substr(pos, end - pos);
    pos = end + (header.compare(end, 2, "\r\n") == 0 ? 2 : 1);
    ++line_number;
    if (line.find('\0') != std::string::npos) {
      FailAt(source, line_number,
             "binary data inside the header; expected text lines up to " +
                 std::string(nrrd ? "a blank line" : "ElementDataFile"));
    }
    if (IsBlankLine(line)) {
      ended = nrrd;  // NRRD's header ends at the first blank line
      continue;
    }
    if (line[0] == '#' || (nrrd && line_number == 1)) continue;
    const size_t equals = line.find('=');
    if (equals == std::string::npos) {
      if (nrrd) continue;  // a NRRD "field: value" line
      FailAt(source, line_number,
             "expected \"Key = value\", found " + QuoteForMessage(line));
    }
    std::string key = TrimLine(line.substr(0, equals));
    if (nrrd && !key.empty() && key.back() == ':') key.pop_back();  // ":="
    const std::string value = TrimLine(line.substr(equals + 1));
    if (key == "ElementDataFile") {
      ended = true;  // the image data follows
      continue;
    }
    if (key.compare(0, 9, "Seq_Frame") != 0) continue;
    const size_t underscore = key.find('_', 9);
    const std::string digits = key.substr(9, underscore - 9);
    if (underscore == std::string::npos || digits.empty() ||
        digits.size() > 9 ||
        digits.find_first_not_of("0123456789") != std::string::npos) {
      FailAt(source, line_number,
             "expected a key Seq_FrameNNNN_<field>, found " +
                 QuoteForMessage(key));
    }
    const int frame = std::stoi(digits);
    frames.insert(frame);
    const std::string field = key.substr(underscore + 1);
    std::map<int, PlusField>* target = nullptr;
    if (field == "Timestamp") {
      target = &timestamps;
    } else if (EndsWith(field, "TransformStatus") && field.size() > 15) {
      target = &statuses[field.substr(0, field.size() - 15)];
    } else if (EndsWith(field, "Transform") && field.size() > 9) {
      target = &transforms[field.substr(0, field.size() - 9)];
    }
    if (target == nullptr) continue;
    const auto [at, added] =
        target->emplace(frame, PlusField{value, line_number});
    // A frame's transforms may each repeat its one Timestamp.
    if (!added && !(target == &timestamps && at->second.value == value)) {
      FailAt(source, line_number,
             "frame " + std::to_string(frame) + " has a second " + field +
                 " field; expected one");
    }
  }
  if (cut && !ended) {
    throw InputError(
        source + ": the header does not end within the first " +
        std::to_string(header.size()) + " bytes (no " +
        (nrrd ? "blank line" : "ElementDataFile line") +
        " there); a longer header is not read, rather than read in part");
  }

  PoseRecording recording;
  recording.source = source;
  recording.format = PoseFormat::kPlus;
  const std::vector<TransformStep> chain =
      ChooseTransform(source, TransformNames(transforms, statuses),
                      transform_name, &recording.transform_name);
  if (chain.size() > 1) {
    recording.notes.push_back(recording.transform_name + " = " +
                              DescribeTransformChain(chain) +
                              " (composed per frame)");
  }
  int frames_without_status = 0;
  bool frames_without_time = false;
  std::vector<double> values;
  std::vector<Rigid3> parts(chain.size());
  for (int frame : frames) {
    // The first reason the frame cannot be used, if any.
    std::string skip;
    bool has_status = true;
    for (size_t i = 0; i < chain.size() && skip.empty(); ++i) {
      const std::string field = chain[i].name + "Transform";
      // One transform read: the reasons name no transform, as before.
      const std::string prefix = chain.size() == 1 ? "" : chain[i].name;
      const auto& matrices = transforms[chain[i].name];
      const auto& states = statuses[chain[i].name];
      const auto matrix = matrices.find(frame);
      const auto state = states.find(frame);
      has_status = has_status && state != states.end();
      if (state != states.end() && Lower(state->second.value) != "ok") {
        skip = prefix + "TransformStatus " + state->second.value;
        break;
      }
      if (matrix == matrices.end()) {
        if (state != states.end()) {
          FailAt(source, state->second.line,
                 "frame " + std::to_string(frame) + " has status OK but no " +
                     field + " field");
        }
        skip = "no " + field;
        break;
      }
      const PlusField& text = matrix->second;
      std::string problem = ParseNumbers(text.value, field, &values);
      if (problem.empty() && values.size() != 16) {
        problem = "expected 16 numbers (" + field +
                  ", a 4x4 matrix row-major), found " +
                  std::to_string(values.size());
      }
      if (problem.empty()) problem = ToRigid(FromValues(values), &parts[i]);
      if (!problem.empty()) FailAt(source, text.line, problem);
      if (IsIdentityPlaceholder(FromValues(values))) {
        skip = "identity placeholder " + field;
      }
    }
    if (!skip.empty()) {
      recording.skipped.push_back({frame, skip, std::to_string(frame)});
      continue;
    }
    frames_without_status += !has_status;
    AddPose(ComposeTransformChain(chain, parts), frame, std::to_string(frame),
            &recording);
    const auto time = timestamps.find(frame);
    if (time == timestamps.end()) {
      frames_without_time = true;
      continue;
    }
    double seconds = 0.0;
    if (!ParseFiniteDouble(time->second.value, &seconds)) {
      FailAt(source, time->second.line,
             "expected a number (Timestamp, seconds), found " +
                 QuoteForMessage(time->second.value, 40));
    }
    recording.timestamps_s.push_back(seconds);
  }
  // Timed only when every used frame is.
  if (frames_without_time) recording.timestamps_s.clear();
  if (frames_without_status > 0) {
    recording.notes.push_back(
        std::to_string(frames_without_status) + " of " +
        std::to_string(frames.size()) +
        " frames have no TransformStatus field (older PLUS versions wrote "
        "none): their poses are used as valid");
  }
  return recording;
}

PoseRecording ReadPoseCsv(const std::string& path, const std::string& tool) {
  TextReader reader(path);
  std::string line;
  if (!reader.NextLine(&line) || IsBlankLine(line)) {
    reader.Fail(
        "expected a header row naming Tx, Ty, Tz, Q0, Qx, Qy, Qz, found " +
        (line.empty() ? std::string("nothing") : QuoteForMessage(line)));
  }
  const size_t num_columns = std::count(line.begin(), line.end(), ',') + 1;
  if (num_columns > kMaxCsvColumns) {
    reader.Fail("expected a header row of at most " +
                std::to_string(kMaxCsvColumns) + " columns, found " +
                std::to_string(num_columns));
  }
  const std::vector<std::string> header = SplitCsv(line, kMaxCsvColumns);
  if (IsNdiToolTrackerHeader(header)) {
    return ParseNdiToolTrackerCsv(header, tool, &reader);
  }
  if (!tool.empty()) {
    reader.Fail("a tool was chosen (" + QuoteForMessage(tool) +
                ") but the file is no NDI ToolTracker export (its header "
                "does not start with \"Tools\"); expected one tool per file");
  }
  const CsvColumns columns = FindCsvColumns(header, &reader);
  PoseRecording recording;
  recording.source = path;
  recording.format = PoseFormat::kCsv;
  int row = 0;
  while (reader.NextLine(&line)) {
    if (IsBlankLine(line)) continue;
    const std::vector<std::string> fields = SplitCsv(line, columns.needed);
    const CsvRow parsed = ParseCsvRow(fields, header, columns, reader);
    const std::string id = columns.frame >= 0 && !fields[columns.frame].empty()
                               ? fields[columns.frame]
                               : std::to_string(row);
    if (parsed.skip_reason.empty()) {
      AddPose(parsed.pose, row, id, &recording);
      if (columns.error >= 0) {
        recording.tracking_error_mm.push_back(parsed.error_mm);
      }
    } else {
      recording.skipped.push_back({row, parsed.skip_reason, id});
    }
    ++row;
  }
  if (row == 0) reader.Fail("expected pose rows after the header row");
  return recording;
}

std::string PoseMatricesText(const PoseRecording& recording) {
  std::string out;
  for (const Rigid3& pose : recording.poses) {
    for (int row = 0; row < 4; ++row) {
      out += FormatMatrixRow(pose.matrix(), row) + "\n";
    }
    out += "\n";
  }
  return out;
}

void WritePoseMatrices(const std::string& path,
                       const PoseRecording& recording) {
  WriteFileAtomically(path, PoseMatricesText(recording));
}

std::string PlusSequenceText(const PoseRecording& recording,
                             const std::string& transform_name) {
  const std::vector<std::pair<int, int>> frames = FramesInOrder(recording);
  std::string out =
      "ObjectType = Image\nNDims = 3\nAnatomicalOrientation = RAI\n"
      "BinaryData = True\nBinaryDataByteOrderMSB = False\n"
      "CompressedData = False\nDimSize = 0 0 " +
      std::to_string(frames.size()) +
      "\nElementSpacing = 1 1 1\nElementType = MET_UCHAR\nOffset = 0 0 0\n"
      "TransformMatrix = 1 0 0 0 1 0 0 0 1\n";
  for (const auto& [frame, pose_index] : frames) {
    char prefix[32];
    std::snprintf(prefix, sizeof(prefix), "Seq_Frame%04d_", frame);
    const Eigen::Matrix4d m = pose_index < 0
                                  ? Eigen::Matrix4d::Identity()
                                  : recording.poses[pose_index].matrix();
    std::string numbers;
    for (int row = 0; row < 4; ++row) {
      numbers += (row == 0 ? "" : " ") + FormatMatrixRow(m, row);
    }
    out +=
        prefix + std::string("FrameNumber = ") + std::to_string(frame) + "\n";
    if (pose_index >= 0 && !recording.timestamps_s.empty()) {
      // 17 digits: the double read back is the one written.
      out += prefix + StringPrintf("Timestamp = %.17g\n",
                                   recording.timestamps_s[pose_index]);
    }
    out += prefix + transform_name + "Transform = " + numbers + "\n" + prefix +
           transform_name +
           "TransformStatus = " + (pose_index < 0 ? "MISSING" : "OK") + "\n" +
           prefix + "ImageStatus = INVALID\n";
  }
  return out + "ElementDataFile = LOCAL\n";
}

void WritePlusSequence(const std::string& path, const PoseRecording& recording,
                       const std::string& transform_name) {
  WriteFileAtomically(path, PlusSequenceText(recording, transform_name));
}

std::string PoseCsvText(const PoseRecording& recording) {
  const bool has_error = !recording.tracking_error_mm.empty();
  if (has_error) {
    CHECK_EQ(recording.tracking_error_mm.size(), recording.poses.size());
  }
  std::string out = std::string("Frame,State,Q0,Qx,Qy,Qz,Tx,Ty,Tz") +
                    (has_error ? ",Error" : "") + "\n";
  for (const auto& [frame, pose_index] : FramesInOrder(recording)) {
    out += std::to_string(frame);
    if (pose_index < 0) {
      out += std::string(",Missing,,,,,,,") + (has_error ? "," : "") + "\n";
      continue;
    }
    const Rigid3& pose = recording.poses[pose_index];
    Eigen::Quaterniond q(pose.linear());
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // the same rotation
    char buffer[256];
    std::snprintf(buffer, sizeof(buffer),
                  ",OK,%.*f,%.*f,%.*f,%.*f,%.*f,%.*f,%.*f",
                  kCsvQuaternionDecimals, q.w(), kCsvQuaternionDecimals, q.x(),
                  kCsvQuaternionDecimals, q.y(), kCsvQuaternionDecimals, q.z(),
                  kCsvTranslationDecimals, pose.translation().x(),
                  kCsvTranslationDecimals, pose.translation().y(),
                  kCsvTranslationDecimals, pose.translation().z());
    out += buffer;
    if (has_error) {
      out += StringPrintf(",%.4f", recording.tracking_error_mm[pose_index]);
    }
    out += "\n";
  }
  return out;
}

void WritePoseCsv(const std::string& path, const PoseRecording& recording) {
  WriteFileAtomically(path, PoseCsvText(recording));
}

}  // namespace ciscal
