#include "ciscal/core/ndi_tooltracker_csv.h"

#include <cmath>
#include <map>

#include "ciscal/core/error.h"
#include "ciscal/core/pose_io_internal.h"
#include "ciscal/core/string_util.h"

namespace ciscal {
namespace {

using pose_io_internal::AddPose;
using pose_io_internal::Lower;
using pose_io_internal::PoseFromQuaternion;
using pose_io_internal::SplitCsv;

// The columns after a tool's name, and their offsets from it.
constexpr const char* kToolColumns[] = {"Frame", "Face", "State", "Q0",
                                        "Qx",    "Qy",   "Qz",    "Tx",
                                        "Ty",    "Tz",   "Error", "Markers"};
constexpr int kFrame = 1, kState = 3, kQ0 = 4, kTx = 8, kError = 11,
              kMarkers = 12, kToolFields = 13;
constexpr const char* kMarkerColumns[] = {"State", "Tx", "Ty", "Tz"};
constexpr int kMarkerFields = 4;

std::string Column(size_t index) { return std::to_string(index + 1); }

std::vector<std::string> Quoted(const std::vector<std::string>& names) {
  std::vector<std::string> quoted;
  for (const std::string& name : names) quoted.push_back(QuoteForMessage(name));
  return quoted;
}

bool IsLostValue(double value) {
  return std::fabs(value - kNdiLostValue) < 1e-6 * std::fabs(kNdiLostValue);
}

// The tool names of the header row, checking its layout.
std::vector<std::string> ParseHeader(const std::vector<std::string>& header,
                                     const TextReader& reader) {
  std::vector<std::string> tools;
  size_t c = 1;
  while (c < header.size() && !header[c].empty()) {
    for (int k = 0; k < kToolFields - 1; ++k) {
      const size_t at = c + 1 + k;
      if (at >= header.size() || Lower(header[at]) != Lower(kToolColumns[k])) {
        reader.Fail("header column " + Column(at) + ": expected \"" +
                    kToolColumns[k] +
                    "\" (NDI ToolTracker: <tool>,Frame,"
                    "Face,State,Q0,Qx,Qy,Qz,Tx,Ty,Tz,Error,Markers per tool), "
                    "found " +
                    (at < header.size() ? QuoteForMessage(header[at])
                                        : std::string("the end of the row")));
      }
    }
    tools.push_back(header[c]);
    c += kToolFields;
    const auto marker_block = [&](size_t at) {
      for (int k = 0; k < kMarkerFields; ++k) {
        if (at + k >= header.size() ||
            Lower(header[at + k]) != Lower(kMarkerColumns[k])) {
          return false;
        }
      }
      return true;
    };
    while (marker_block(c)) c += kMarkerFields;
  }
  for (; c < header.size(); ++c) {
    if (!header[c].empty()) {
      reader.Fail("header column " + Column(c) +
                  ": expected empty padding after the tools, found " +
                  QuoteForMessage(header[c]));
    }
  }
  if (tools.empty()) {
    reader.Fail(
        "expected a tool name after \"Tools\" (NDI ToolTracker "
        "header), found none");
  }
  return tools;
}

int ChooseTool(const std::vector<std::string>& tools, const std::string& tool,
               const TextReader& reader) {
  if (tool.empty()) {
    if (tools.size() == 1) return 0;
    reader.Fail("the file holds " + std::to_string(tools.size()) + " tools (" +
                Join(Quoted(tools)) +
                "); choose one by a part of its name, port or serial number "
                "(--tool=...)");
  }
  std::vector<int> matches;
  for (size_t i = 0; i < tools.size(); ++i) {
    if (Lower(tools[i]).find(Lower(tool)) != std::string::npos) {
      matches.push_back(static_cast<int>(i));
    }
  }
  if (matches.size() == 1) return matches[0];
  if (matches.empty()) {
    reader.Fail("no tool matches " + QuoteForMessage(tool) +
                "; the file holds " + Join(Quoted(tools)));
  }
  std::vector<std::string> names;
  for (int i : matches) names.push_back(tools[i]);
  reader.Fail(QuoteForMessage(tool) + " matches " +
              std::to_string(matches.size()) + " tools (" +
              Join(Quoted(names)) + "); give more of the name");
}

// Reads one data row's fields for the chosen tool.
class RowParser {
 public:
  RowParser(const std::vector<std::string>& fields, const std::string& tool,
            const TextReader& reader)
      : fields_(fields), tool_(tool), reader_(reader) {}

  // The number in column `at`, named `what` in messages; refuses NDI's
  // lost value (the row's State said OK).
  double Number(size_t at, const std::string& what) const {
    double value = 0.0;
    if (!ParseFiniteDouble(fields_[at], &value)) {
      reader_.Fail("expected a number in column " + Column(at) + " (" + what +
                   " of tool " + QuoteForMessage(tool_) + "), found " +
                   QuoteForMessage(fields_[at], 40));
    }
    if (IsLostValue(value)) {
      reader_.Fail("column " + Column(at) + " (" + what + " of tool " +
                   QuoteForMessage(tool_) +
                   "): NDI's lost-tool value -3.697314E+028 where the State "
                   "is OK; expected a measurement");
    }
    return value;
  }

  Vec3 Point(size_t at, const std::string& what) const {
    const Vec3 p(Number(at, what + " Tx"), Number(at + 1, what + " Ty"),
                 Number(at + 2, what + " Tz"));
    if (p.cwiseAbs().maxCoeff() > TextReader::kMaxAbsCoordinate) {
      reader_.Fail("column " + Column(at) + " (" + what + " of tool " +
                   QuoteForMessage(tool_) +
                   "): expected a coordinate within +-1e9 mm");
    }
    return p;
  }

 private:
  const std::vector<std::string>& fields_;
  const std::string& tool_;
  const TextReader& reader_;
};

int ParseCount(const std::string& field, int max, size_t at,
               const std::string& what, const TextReader& reader) {
  char* end = nullptr;
  const long value = std::strtol(field.c_str(), &end, 10);
  if (field.empty() || *end != '\0' || value < (what == "Markers" ? 0 : 1) ||
      value > max) {
    reader.Fail("expected " + what + " (a whole number from " +
                (what == "Markers" ? "0" : "1") + " to " + std::to_string(max) +
                ") in column " + Column(at) + ", found " +
                QuoteForMessage(field, 40));
  }
  return static_cast<int>(value);
}

}  // namespace

bool IsNdiToolTrackerHeader(const std::vector<std::string>& header) {
  return !header.empty() && Lower(header[0]) == "tools";
}

PoseRecording ReadNdiToolTrackerCsv(const std::string& path,
                                    const std::string& tool) {
  TextReader reader(path);
  std::string line;
  reader.NextLine(&line);
  const std::vector<std::string> header = SplitCsv(line);
  if (!IsNdiToolTrackerHeader(header)) {
    reader.Fail(
        "expected NDI ToolTracker's header row starting with "
        "\"Tools\", found " +
        QuoteForMessage(line));
  }
  return ParseNdiToolTrackerCsv(header, tool, &reader);
}

PoseRecording ParseNdiToolTrackerCsv(const std::vector<std::string>& header,
                                     const std::string& tool,
                                     TextReader* reader) {
  const std::vector<std::string> tools = ParseHeader(header, *reader);
  const std::string& name = tools[ChooseTool(tools, tool, *reader)];
  PoseRecording recording;
  recording.source = reader->path();
  recording.format = PoseFormat::kCsv;
  recording.tool_name = name;
  std::map<std::string, int> lost;  // per state
  std::string incomplete;  // the first used frame lacking a marker, and why
  int num_incomplete = 0;
  int num_markers = -1;  // of the first used frame
  int row = 0;
  std::string line;
  while (reader->NextLine(&line)) {
    if (line.find_first_not_of(" \t\r\n,") == std::string::npos) continue;
    const std::vector<std::string> fields = SplitCsv(line);
    const int num_tools = ParseCount(fields[0], static_cast<int>(tools.size()),
                                     0, "the number of tools", *reader);
    bool found = false;
    size_t c = 1;
    for (int t = 0; t < num_tools; ++t) {
      if (c + kToolFields > fields.size()) {
        reader->Fail("tool " + std::to_string(t + 1) + " of " +
                     std::to_string(num_tools) + " needs columns " + Column(c) +
                     " to " + Column(c + kToolFields - 1) +
                     " (<tool>,Frame,...,Markers) but the row has " +
                     std::to_string(fields.size()) + " (truncated row?)");
      }
      const std::string& row_tool = fields[c];
      bool known = false;
      for (const std::string& header_tool : tools) {
        known = known || header_tool == row_tool;
      }
      if (!known) {
        reader->Fail("column " + Column(c) + ": unknown tool " +
                     QuoteForMessage(row_tool) + "; the header names " +
                     Join(Quoted(tools)));
      }
      const int m = ParseCount(fields[c + kMarkers], kNdiMaxMarkers,
                               c + kMarkers, "Markers", *reader);
      const size_t end = c + kToolFields + kMarkerFields * m;
      if (end > fields.size()) {
        reader->Fail("tool " + QuoteForMessage(row_tool) + " announces " +
                     std::to_string(m) + " markers, which need columns " +
                     Column(c + kToolFields) + " to " + Column(end - 1) +
                     ", but the row has " + std::to_string(fields.size()) +
                     " (truncated row?)");
      }
      if (row_tool == name) {
        if (found) {
          reader->Fail("column " + Column(c) + ": tool " +
                       QuoteForMessage(name) +
                       " appears twice in the row; expected once");
        }
        found = true;
        const std::string& frame = fields[c + kFrame];
        if (frame.empty() ||
            frame.find_first_not_of("0123456789") != std::string::npos) {
          reader->Fail("expected a frame number in column " +
                       Column(c + kFrame) + " (Frame of tool " +
                       QuoteForMessage(name) + "), found " +
                       QuoteForMessage(frame, 40));
        }
        const std::string& state = fields[c + kState];
        if (Lower(state) != "ok") {
          const std::string reason = "State " + state;
          ++lost[state];
          recording.skipped.push_back({row, reason, frame});
        } else {
          const RowParser parse(fields, name, *reader);
          double q[4];
          for (int k = 0; k < 4; ++k) {
            q[k] = parse.Number(c + kQ0 + k, kToolColumns[kQ0 - 1 + k]);
          }
          Rigid3 pose;
          const std::string problem = PoseFromQuaternion(
              q[0], q[1], q[2], q[3], parse.Point(c + kTx, "T"), &pose);
          if (!problem.empty()) {
            reader->Fail(problem + " (tool " + QuoteForMessage(name) + ")");
          }
          const double error = parse.Number(c + kError, "Error");
          if (error < 0.0) {
            reader->Fail("expected a non-negative Error in column " +
                         Column(c + kError) + ", found " +
                         QuoteForMessage(fields[c + kError]));
          }
          AddPose(pose, row, frame, &recording);
          recording.tracking_error_mm.push_back(error);
          // A frame whose markers are not all seen (or whose count differs
          // from the first frame's) keeps its pose but is left out of the
          // marker frames: the joint model needs every marker of a frame.
          if (num_markers < 0) num_markers = m;
          std::string why;
          if (m != num_markers) {
            why = "has " + std::to_string(m) + " markers, frame " +
                  recording.frame_ids[0] + " " + std::to_string(num_markers);
          }
          Eigen::Matrix3Xd points(3, m);
          for (int k = 0; k < m; ++k) {
            const size_t at = c + kToolFields + kMarkerFields * k;
            const std::string what = "marker " + std::to_string(k + 1);
            if (Lower(fields[at]) != "ok") {
              if (why.empty()) why = "has " + what + " in State " + fields[at];
            } else {
              points.col(k) = parse.Point(at + 1, what);
            }
          }
          if (why.empty()) {
            recording.markers.emplace_back(std::move(points));
            recording.marker_poses.push_back(
                static_cast<int>(recording.poses.size()) - 1);
          } else {
            if (incomplete.empty()) incomplete = "frame " + frame + " " + why;
            ++num_incomplete;
          }
        }
      }
      c = end;
    }
    for (; c < fields.size(); ++c) {
      if (!fields[c].empty()) {
        reader->Fail("column " + Column(c) + ": expected empty padding after " +
                     "the row's " + std::to_string(num_tools) +
                     " tools, found " + QuoteForMessage(fields[c], 40));
      }
    }
    if (!found) {
      ++lost["tool not in the row"];
      recording.skipped.push_back(
          {row, "tool not in the row", std::to_string(row)});
    }
    ++row;
  }
  if (row == 0) reader->Fail("expected data rows after the header row");
  if (recording.poses.empty()) {
    std::vector<std::string> counts;
    for (const auto& [state, count] : lost) {
      counts.push_back(std::to_string(count) + " " + state);
    }
    reader->Fail("no row has tool " + QuoteForMessage(name) + " in State OK (" +
                 Join(counts) + "); expected at least one tracked frame");
  }
  if (num_markers == 0) {
    recording.markers.clear();
    recording.marker_poses.clear();
  }
  if (num_incomplete > 0) {
    recording.notes.push_back(
        "the marker model leaves out " + std::to_string(num_incomplete) +
        " of " + std::to_string(recording.poses.size()) +
        " tracked frames, whose markers were not all seen (" + incomplete +
        (num_incomplete > 1 ? ", ..." : "") + "); the pose model uses them");
  }
  return recording;
}

}  // namespace ciscal
