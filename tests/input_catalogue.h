#ifndef CISCAL_TESTS_INPUT_CATALOGUE_H_
#define CISCAL_TESTS_INPUT_CATALOGUE_H_

// The tables behind the bad-input catalogue (bad_input_catalogue_test.cc):
// the readers, the apps that read their files, and the bad and the
// acceptable variants of a good file. To cover a new reader, add a row to
// CatalogueReaders(); a new app, a row to CatalogueApps(). Every case then
// runs against it.

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace ciscal {

struct CatalogueReader {
  // The file kind, as in "<root>-<name>.txt".
  std::string name;
  // Reads `path` and returns what the matching writer makes of the result:
  // two readings agree when these texts are equal. Throws InputError.
  std::function<std::string(const std::string& path)> read_and_rewrite;
  // False for free-text files (no header counts): the cases about counts do
  // not apply, and a file without any data line is refused at its end.
  bool counted_header = true;
  // A free-text reader's refusal of a file without any of its data lines.
  std::string none_found;
  // The good file's text, for a kind the PA data sets do not hold (its
  // first line a header, its second a point "..., z"); null: the set's.
  std::function<std::string()> good_text;
};

// Every reader of ciscal/core/pa1_io.h and ciscal/core/pa2_io.h.
const std::vector<CatalogueReader>& CatalogueReaders();

// In a free-text expectation: the reader's own none_found message.
inline constexpr char kNoDataLines[] = "<the reader's none_found>";

// Where a refusal must point and what it must say.
struct Expectation {
  int line = 0;      // 0: a message without a line number (missing file)
  std::string says;  // a part of the message
};

struct BadInput {
  std::string name;
  // The bad file made from the good one; nullopt: no file at all.
  std::function<std::optional<std::string>(const std::string& good)> make;
  // What a reader with a counted header must answer, given the bad text.
  std::function<Expectation(const std::string& bad)> counted;
  // The same for a free-text reader; empty when the case does not apply.
  std::function<Expectation(const std::string& bad)> free_text;
};

// Every bad file the issue lists (and a few more).
const std::vector<BadInput>& BadInputs();

// Files that must read exactly as the good file does.
struct GoodVariant {
  std::string name;
  std::function<std::string(const std::string& good)> make;
};
const std::vector<GoodVariant>& GoodVariants();

// What of a program's run must not change when its input is written
// differently: the files it writes, what it prints (with the data set's
// root replaced), or only its success (output with run times in it).
enum class CatalogueOutput { kFiles, kStdout, kExitCode };

// A program that reads files of a data set root.
struct CatalogueApp {
  std::string name;
  std::string binary;
  // The kinds it needs, and those it reads only when they exist.
  std::vector<std::string> inputs;
  std::vector<std::string> optional_inputs;
  // Its command line for the data set `root`, writing into `out_dir`.
  std::function<std::string(const std::string& root,
                            const std::string& out_dir)>
      command;
  CatalogueOutput output = CatalogueOutput::kFiles;
};
const std::vector<CatalogueApp>& CatalogueApps();

// Bad pose recordings (malformed NDI ToolTracker exports), read
// by ReadPoseRecording and by pivot_app --poses.
struct PoseBadInput {
  std::string name;
  std::string file;  // its name; the extension selects the reader
  std::string text;
  Expectation expected;
};
const std::vector<PoseBadInput>& PoseBadInputs();

// Good pose recordings and variants that must read exactly as they do
// (line ends, byte order mark): the fixtures of data/poses and an NDI
// ToolTracker file.
struct PoseGoodInput {
  std::string name;
  std::string file;
  std::string text;
};
const std::vector<PoseGoodInput>& PoseGoodInputs();

}  // namespace ciscal

#endif  // CISCAL_TESTS_INPUT_CATALOGUE_H_
