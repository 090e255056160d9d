#ifndef CISCAL_CORE_NDI_TOOLTRACKER_CSV_H_
#define CISCAL_CORE_NDI_TOOLTRACKER_CSV_H_

#include <string>
#include <vector>

#include "ciscal/core/pose_io.h"
#include "ciscal/core/text_reader.h"

namespace ciscal {

// NDI ToolTracker's CSV export (Polaris, Vega), one row per tracker frame:
//
//   header: Tools, then per tool
//           <tool name>,Frame,Face,State,Q0,Qx,Qy,Qz,Tx,Ty,Tz,Error,Markers
//           and four State,Tx,Ty,Tz blocks; padded with empty fields;
//   row:    the number of tools, then per tool the same 13 fields, where
//           Markers is this row's marker count M, followed by M
//           State,Tx,Ty,Tz blocks; rows are padded to one width.
//
// The tool name is "Port N: <ROM name>  s/n:<serial>". Q0 is the
// quaternion's scalar part, T the translation (mm); a marker m of the tool
// is measured at R(q) m + T. A tool that is not tracked has a State other
// than OK (Missing, Too Few Markers, Interference, ...), M = 20, and the
// sentinel -3.697314E+028 (kNdiLostValue) in every number.

inline constexpr double kNdiLostValue = -3.697314e28;
// Far above any tool's markers; a count above it is a damaged row.
inline constexpr int kNdiMaxMarkers = 100;

// Whether a CSV header row is ToolTracker's (its first field is "Tools").
bool IsNdiToolTrackerHeader(const std::vector<std::string>& header);

// Reads the tool `tool` names (a case-insensitive substring of its name:
// port, ROM name or serial number); empty chooses the file's only tool, and
// with several tools the file is refused with their names. Rows in which
// the tool's State is not OK are skipped and counted by state
// ("State Too Few Markers"). Returns its poses, the Frame column as frame
// ids, the Error column as tracking errors and the markers of the rows in
// which all of them are OK (for the joint marker model). Throws
// InputError "file:line: ..." for a malformed row (shorter than its Markers
// count, an unknown tool, a non-number, a lost value in an OK row) and when
// no row has the tool OK.
PoseRecording ReadNdiToolTrackerCsv(const std::string& path,
                                    const std::string& tool);
// The same from a reader positioned after the header row `header`.
PoseRecording ParseNdiToolTrackerCsv(const std::vector<std::string>& header,
                                     const std::string& tool,
                                     TextReader* reader);

}  // namespace ciscal

#endif  // CISCAL_CORE_NDI_TOOLTRACKER_CSV_H_
