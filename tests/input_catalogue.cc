#include "tests/input_catalogue.h"

#include "ciscal/core/pa1_io.h"
#include "ciscal/core/pa2_io.h"
#include "ciscal/core/point_list_io.h"
#include "ciscal/core/string_util.h"
#include "tests/ndi_fixture.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

// The good files are written by our writers: LF line ends, the header on
// line 1 and the first point ("x, y, z", or "... = x, y, z") on line 2.
std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  size_t begin = 0;
  while (begin < text.size()) {
    size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    lines.push_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  return lines;
}

// Each line with its line end.
std::string JoinLines(const std::vector<std::string>& lines) {
  return lines.empty() ? "" : Join(lines, "\n") + "\n";
}

// The number of lines, counting a last line without a line end.
int LineCount(const std::string& text) { return Lines(text).size(); }

std::string ReplaceAll(std::string text, const std::string& from,
                       const std::string& to) {
  for (size_t pos = 0; (pos = text.find(from, pos)) != std::string::npos;
       pos += to.size()) {
    text.replace(pos, from.size(), to);
  }
  return text;
}

// The good file with line `number` (1-based) changed by `edit`.
std::string EditLine(const std::string& good, int number,
                     const std::function<std::string(std::string)>& edit) {
  std::vector<std::string> lines = Lines(good);
  lines[number - 1] = edit(lines[number - 1]);
  return JoinLines(lines);
}

// The first point's z coordinate replaced by `token`.
std::string WithZ(const std::string& good, const std::string& token) {
  return EditLine(good, 2, [&](const std::string& line) {
    return line.substr(0, line.rfind(',') + 1) + " " + token;
  });
}

// The header's first count replaced by `token`.
std::string WithFirstCount(const std::string& good, const std::string& token) {
  return EditLine(good, 1, [&](const std::string& line) {
    return token + line.substr(line.find(','));
  });
}

template <typename T>
std::function<std::string(const std::string&)> Rewriter(
    T (*read)(const std::string&),
    void (*write)(const std::string&, const T&)) {
  return [read, write](const std::string& path) {
    TempDir dir;
    const std::string out = dir.path() + "/rewritten.txt";
    write(out, read(path));
    return ReadFileToString(out);
  };
}

std::function<Expectation(const std::string&)> At(int line,
                                                  const std::string& says) {
  return [line, says](const std::string&) { return Expectation{line, says}; };
}

// On the last line of the bad file.
std::function<Expectation(const std::string&)> AtEnd(const std::string& says) {
  return [says](const std::string& bad) {
    return Expectation{LineCount(bad), says};
  };
}

const std::string kNotANumber = "expected a finite number";
const std::string kNotThreeNumbers = "expected 3 numbers \"x, y, z\"";
const std::string kBadCount = "must be between 1 and 10000000";

}  // namespace

const std::vector<CatalogueReader>& CatalogueReaders() {
  static const std::vector<CatalogueReader> readers = {
      {"calbody", Rewriter(ReadCalBody, WriteCalBody)},
      {"calreadings", Rewriter(ReadCalReadings, WriteCalReadings)},
      {"empivot", Rewriter(ReadEmPivot, WriteEmPivot)},
      {"optpivot", Rewriter(ReadOptPivot, WriteOptPivot)},
      {"output1", Rewriter(ReadOutput1, WriteOutput1)},
      {"auxilliary1", Rewriter(ReadAuxiliary, WriteAuxiliary),
       /*counted_header=*/false,
       "expected a line \"EM|Optical pivot post actual|est position = x, y, "
       "z\", found none"},
      // PA2.
      {"ct-fiducials", Rewriter(ReadCtFiducials, WriteCtFiducials)},
      {"em-fiducialss", Rewriter(ReadEmFiducials, WriteEmFiducials)},
      {"EM-nav", Rewriter(ReadEmNav, WriteEmNav)},
      {"output2", Rewriter(ReadOutput2, WriteOutput2)},
      {"auxilliary2", Rewriter(ReadAuxiliary2, WriteAuxiliary2),
       /*counted_header=*/false,
       "expected lines \"k WRT world: x, y, z\" and \"k WRT CT: x, y, z\" "
       "for navigation frames k = 0, 1, ..., found none"},
      // Point registration: register_app's landmark lists.
      {"landmarks",
       [](const std::string& path) {
         return FormatPointList(PointListFormat::kCsv, ReadPointList(path));
       },
       /*counted_header=*/false,
       "expected point lines \"x, y, z\" or \"label, x, y, z\" (after an "
       "optional header line naming those columns), found none",
       [] {
         return std::string(
             "x, y, z\n12.5, -3.25, 40\n-60, 8, 15.75\n30, 55.5, -20\n"
             "-15, -45, -35.5\n70.25, 20, 5\n");
       }},
  };
  return readers;
}

const std::vector<BadInput>& BadInputs() {
  using Text = std::optional<std::string>;
  static const std::vector<BadInput> cases = {
      {"missing", [](const std::string&) -> Text { return std::nullopt; },
       At(0, "cannot open file: No such file or directory"),
       At(0, "cannot open file: No such file or directory")},
      {"empty", [](const std::string&) -> Text { return ""; },
       At(1, "the file is empty; expected a header \""), At(1, kNoDataLines)},
      {"header_only",
       [](const std::string& good) -> Text { return Lines(good)[0] + "\n"; },
       At(1, "but the file has only 0 (truncated"), At(1, kNoDataLines)},
      // Cut inside a line, as a full disk leaves it.
      {"truncated",
       [](const std::string& good) -> Text {
         const std::vector<std::string> lines = Lines(good);
         const size_t middle = std::max<size_t>(1, lines.size() / 2);
         const std::vector<std::string> kept(lines.begin(),
                                             lines.begin() + middle);
         return JoinLines(kept) +
                lines[middle].substr(0, lines[middle].find(',') + 1);
       },
       AtEnd("(truncated, or a wrong count in the header)"),
       AtEnd(kNotThreeNumbers)},
      {"too_few_lines",
       [](const std::string& good) -> Text {
         std::vector<std::string> lines = Lines(good);
         lines.pop_back();
         return JoinLines(lines);
       },
       AtEnd("but the file has only"), nullptr},
      {"too_many_lines",
       [](const std::string& good) -> Text {
         return good + Lines(good).back() + "\n";
       },
       At(1, "(a wrong count in the header?)"), nullptr},
      {"not_a_number",
       [](const std::string& good) -> Text { return WithZ(good, "12.3abc"); },
       At(2, kNotANumber + " "), At(2, kNotANumber)},
      {"nan",
       [](const std::string& good) -> Text { return WithZ(good, "nan"); },
       At(2, kNotANumber), At(2, kNotANumber)},
      {"inf",
       [](const std::string& good) -> Text { return WithZ(good, "-Infinity"); },
       At(2, kNotANumber), At(2, kNotANumber)},
      {"overflow",
       [](const std::string& good) -> Text { return WithZ(good, "1e999"); },
       At(2, kNotANumber), At(2, kNotANumber)},
      // strtod reads hex floats; the formats define decimal numbers only
      // (0x1p3 in a calbody moved the optical post 3 mm).
      {"hex_float",
       [](const std::string& good) -> Text { return WithZ(good, "0x1p3"); },
       At(2, kNotANumber), At(2, kNotANumber)},
      {"out_of_range",
       [](const std::string& good) -> Text { return WithZ(good, "1e300"); },
       At(2, "expected a coordinate within +-1e9 mm"),
       At(2, "expected a coordinate within +-1e9 mm")},
      {"two_columns",
       [](const std::string& good) -> Text {
         return EditLine(good, 2, [](const std::string& line) {
           return line.substr(0, line.rfind(','));
         });
       },
       At(2, kNotThreeNumbers + " ("), At(2, kNotThreeNumbers)},
      {"four_columns",
       [](const std::string& good) -> Text {
         return EditLine(good, 2,
                         [](const std::string& line) { return line + ", 1"; });
       },
       At(2, "found 4 fields"), At(2, "found 4 fields")},
      {"negative_count",
       [](const std::string& good) -> Text {
         return WithFirstCount(good, "-5");
       },
       At(1, kBadCount + ", found \"-5\""), nullptr},
      {"zero_count",
       [](const std::string& good) -> Text {
         return WithFirstCount(good, "0");
       },
       At(1, kBadCount), nullptr},
      {"count_1e12",
       [](const std::string& good) -> Text {
         return WithFirstCount(good, "1000000000000");
       },
       At(1, kBadCount + ", found \"1000000000000\""), nullptr},
      {"count_overflows",
       [](const std::string& good) -> Text {
         return WithFirstCount(good, std::string(40, '9'));
       },
       At(1, kBadCount), nullptr},
      {"fractional_count",
       [](const std::string& good) -> Text {
         return WithFirstCount(good, "8.5");
       },
       At(1, "must be a whole number, found \"8.5\""), nullptr},
      {"header_without_commas",
       [](const std::string& good) -> Text {
         return EditLine(good, 1, [](const std::string& line) {
           return ReplaceAll(line, ",", " ");
         });
       },
       At(1, "expected a header \""), nullptr},
      {"binary_with_nul",
       [](const std::string&) -> Text {
         return std::string(
             "\x7f"
             "ELF\x02\x01\x01\0\0\0\0junk\n",
             16);
       },
       At(1, "binary data (a NUL byte); expected a text file"),
       At(1, "binary data (a NUL byte); expected a text file")},
      {"nul_on_line_3",
       [](const std::string& good) -> Text {
         return EditLine(good, 3, [](const std::string& line) {
           return line + std::string(1, '\0');
         });
       },
       At(3, "binary data"), At(3, "binary data")},
      {"binary_without_nul",
       [](const std::string&) -> Text {
         std::string bytes;
         for (int i = 0; i < 300; ++i)
           bytes += static_cast<char>(0x80 + i % 120);
         return bytes;
       },
       At(1, "expected a header \""), At(1, kNoDataLines)},
      {"utf16",
       [](const std::string& good) -> Text {
         std::string wide = "\xFF\xFE";
         for (char c : good) wide += std::string(1, c) + '\0';
         return wide;
       },
       At(1, "UTF-16 text"), At(1, "UTF-16 text")},
      {"very_long_number",
       [](const std::string& good) -> Text {
         return WithZ(good, std::string(1 << 20, '7'));
       },
       At(2, kNotANumber), At(2, kNotANumber)},
      {"very_long_line_of_fields",
       [](const std::string& good) -> Text {
         return WithZ(good, "1" + std::string(100000, ','));
       },
       At(2, "found 100003 fields"), At(2, "found 100003 fields")},
  };
  return cases;
}

const std::vector<GoodVariant>& GoodVariants() {
  static const std::vector<GoodVariant> variants = {
      {"crlf",
       [](const std::string& good) { return ReplaceAll(good, "\n", "\r\n"); }},
      {"cr",
       [](const std::string& good) { return ReplaceAll(good, "\n", "\r"); }},
      {"tabs",
       [](const std::string& good) { return ReplaceAll(good, " ", "\t"); }},
      {"crlf_and_tabs",
       [](const std::string& good) {
         return ReplaceAll(ReplaceAll(good, " ", "\t"), "\n", "\r\n");
       }},
      {"utf8_bom",
       [](const std::string& good) { return "\xEF\xBB\xBF" + good; }},
      {"points_without_commas",
       [](const std::string& good) {
         std::vector<std::string> lines = Lines(good);
         for (size_t i = 1; i < lines.size(); ++i) {
           lines[i] = ReplaceAll(lines[i], ",", " ");
         }
         return JoinLines(lines);
       }},
      {"blank_lines",
       [](const std::string& good) {
         return EditLine(
                    good, 2,
                    [](const std::string& line) { return line + "\n \t\n"; }) +
                "\n\n";
       }},
      {"no_final_line_end",
       [](const std::string& good) { return good.substr(0, good.size() - 1); }},
      {"very_long_padding",
       [](const std::string& good) {
         return EditLine(good, 2, [](const std::string& line) {
           return std::string(1 << 20, ' ') + line;
         });
       }},
  };
  return variants;
}

const std::vector<CatalogueApp>& CatalogueApps() {
  static const std::vector<CatalogueApp> apps = {
      {"pa1_app",
       CISCAL_PA1_APP,
       {"calbody", "calreadings", "empivot", "optpivot"},
       {"output1", "auxilliary1"},
       [](const std::string& root, const std::string& out_dir) {
         return std::string(CISCAL_PA1_APP) + " '" + root + "' --output_dir='" +
                out_dir + "'";
       }},
      // pivot_app and compare_app print their results and write no file.
      {"pivot_app_empivot",
       CISCAL_PIVOT_APP,
       {"empivot"},
       {},
       [](const std::string& root, const std::string&) {
         return std::string(CISCAL_PIVOT_APP) + " --empivot='" + root +
                "-empivot.txt'";
       },
       CatalogueOutput::kStdout},
      {"pivot_app_optpivot",
       CISCAL_PIVOT_APP,
       {"optpivot", "calbody"},
       {},
       [](const std::string& root, const std::string&) {
         return std::string(CISCAL_PIVOT_APP) + " --optpivot='" + root +
                "-optpivot.txt' --calbody='" + root + "-calbody.txt'";
       },
       CatalogueOutput::kStdout},
      {"pivot_app_calreadings",
       CISCAL_PIVOT_APP,
       {"empivot", "calreadings", "calbody"},
       {},
       [](const std::string& root, const std::string&) {
         return std::string(CISCAL_PIVOT_APP) + " --empivot='" + root +
                "-empivot.txt' --calreadings='" + root +
                "-calreadings.txt' --calbody='" + root + "-calbody.txt'";
       },
       CatalogueOutput::kStdout},
      {"compare_app",
       CISCAL_COMPARE_APP,
       {"calbody", "calreadings", "empivot", "optpivot"},
       {"auxilliary1"},
       [](const std::string& root, const std::string&) {
         return std::string(CISCAL_COMPARE_APP) + " '" + root +
                "' --timing_runs=1 --losses=trivial";
       },
       CatalogueOutput::kExitCode},
      // PA2; few trials and low distortion degrees: neither the
      // budget nor the model choice is what is checked here (and both make
      // the sanitizer build's run of these cases slow).
      {"pa2_app",
       CISCAL_PA2_APP,
       {"calbody", "calreadings", "empivot", "optpivot", "ct-fiducials",
        "em-fiducialss", "EM-nav"},
       {"output1", "output2", "auxilliary2"},
       [](const std::string& root, const std::string& out_dir) {
         return std::string(CISCAL_PA2_APP) + " '" + root +
                "' --budget_trials=20 --distortion_max_degree=3 "
                "--output_dir='" +
                out_dir + "'";
       }},
      // Point registration: a landmark list onto itself.
      {"register_app",
       CISCAL_REGISTER_APP,
       {"landmarks"},
       {},
       [](const std::string& root, const std::string&) {
         return std::string(CISCAL_REGISTER_APP) + " --moving='" + root +
                "-landmarks.txt' --fixed='" + root + "-landmarks.txt'";
       },
       CatalogueOutput::kStdout},
  };
  return apps;
}

const std::vector<PoseBadInput>& PoseBadInputs() {
  static const std::vector<PoseBadInput> cases = [] {
    const int width = 60;
    const std::string head = NdiHeaderRow(1, width);
    const std::string good =
        NdiPadded("1," + NdiToolFields(kNdiTool1, 1, true, 0), width);
    const std::string tracked = "1," + NdiToolFields(kNdiTool1, 2, true, 20);
    std::string short_row = tracked.substr(0, tracked.rfind(",OK,"));
    std::string not_a_number = tracked;
    not_a_number.replace(not_a_number.find(",0,0,"), 5, ",0,abc,");
    std::string lost_in_ok = tracked;
    lost_in_ok.replace(lost_in_ok.find(",0.1,4"), 4,
                       std::string(",") + kNdiLost);
    const std::string lost =
        NdiPadded("1," + NdiToolFields(kNdiTool1, 2, false), width);
    std::string bad_count = lost;
    bad_count.replace(bad_count.find(",0,20,"), 6, ",0,999,");
    const std::string two_tools =
        NdiHeaderRow(2, 100) +
        NdiPadded("2," + NdiToolFields(kNdiTool1, 1, true) + "," +
                      NdiToolFields(kNdiTool2, 1, true),
                  100);
    return std::vector<PoseBadInput>{
        {"ndi_row_shorter_than_its_markers",
         "tt.csv",
         head + good + short_row + "\n",
         {3,
          "tool \"Port 1: NDI 8700449  s/n:34800017\" announces 4 "
          "markers, which need columns 15 to 30, but the row has 26 "
          "(truncated row?)"}},
        {"ndi_unknown_tool",
         "tt.csv",
         head + good +
             NdiPadded("1," + NdiToolFields(kNdiTool2, 2, true, 0), width),
         {3,
          "column 2: unknown tool \"Port 2: NDI 8700338  s/n:34800042\"; "
          "the header names \"Port 1: NDI 8700449  s/n:34800017\""}},
        {"ndi_not_a_number",
         "tt.csv",
         head + good + not_a_number + "\n",
         {3,
          "expected a number in column 8 (Qy of tool \"Port 1: NDI "
          "8700449  s/n:34800017\"), found \"abc\""}},
        {"ndi_lost_value_in_a_tracked_row",
         "tt.csv",
         head + good + lost_in_ok + "\n",
         {3,
          "column 13 (Error of tool \"Port 1: NDI 8700449  "
          "s/n:34800017\"): NDI's lost-tool value -3.697314E+028 where "
          "the State is OK"}},
        {"ndi_all_rows_lost",
         "tt.csv",
         head + NdiPadded("1," + NdiToolFields(kNdiTool1, 1, false), width) +
             lost,
         {3,
          "no row has tool \"Port 1: NDI 8700449  s/n:34800017\" in State "
          "OK (2 Too Few Markers); expected at least one tracked frame"}},
        {"ndi_bad_tool_count",
         "tt.csv",
         head + "x" + good.substr(1),
         {2,
          "expected the number of tools (a whole number from 1 to 1) in "
          "column 1, found \"x\""}},
        {"ndi_bad_marker_count",
         "tt.csv",
         head + bad_count,
         {2,
          "expected Markers (a whole number from 0 to 100) in column 14, "
          "found \"999\""}},
        {"ndi_bad_header",
         "tt.csv",
         "Tools,Port 1,Frame,Face,Status\n" + good,
         {1, "header column 5: expected \"State\""}},
        {"ndi_junk_padding",
         "tt.csv",
         head + good.substr(0, good.size() - 2) + "x\n",
         {2,
          "column 59: expected empty padding after the row's 1 tools, "
          "found \"x\""}},
        {"ndi_no_rows",
         "tt.csv",
         head,
         {1, "expected data rows after the header row"}},
        {"ndi_two_tools_none_chosen",
         "tt.csv",
         two_tools,
         {1,
          "the file holds 2 tools (\"Port 1: NDI 8700449  s/n:34800017\", "
          "\"Port 2: NDI 8700338  s/n:34800042\"); choose one"}},
    };
  }();
  return cases;
}

const std::vector<PoseGoodInput>& PoseGoodInputs() {
  static const std::vector<PoseGoodInput> inputs = {
      {"matrices", "pivot-matrices.txt",
       ReadFileToString(std::string(CISCAL_POSE_DATA_DIR) +
                        "/pivot-matrices.txt")},
      {"plus", "pivot.igs.mha",
       ReadFileToString(std::string(CISCAL_POSE_DATA_DIR) + "/pivot.igs.mha")},
      {"csv", "pivot.csv",
       ReadFileToString(std::string(CISCAL_POSE_DATA_DIR) + "/pivot.csv")},
      {"ndi", "tt.csv", NdiOneToolFile(12)},
  };
  return inputs;
}

}  // namespace ciscal
