// The bad-input catalogue: every case of input_catalogue.h against every
// reader, and against every app that reads that kind of file. A refusal must
// be an InputError (from an app: exit status 1, not a signal) whose message
// is one printable line naming the file and the line and saying what was
// expected, and an app must leave no output file behind. The good variants
// (CRLF, tabs, ...) must read exactly as the good file.

#include <glog/logging.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <optional>

#include "ciscal/core/error.h"
#include "ciscal/core/pose_io.h"
#include "ciscal/sim/synthetic.h"
#include "ciscal/sim/synthetic_pa2.h"
#include "tests/input_catalogue.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

using testing::HasSubstr;
using testing::StartsWith;

// A good data set (every kind the readers know), written once.
class GoodSet {
 public:
  static const GoodSet& Get() {
    static const GoodSet set;
    return set;
  }
  const std::string& root() const { return root_; }
  std::string Path(const std::string& kind) const {
    return root_ + "-" + kind + ".txt";
  }
  const std::string& Text(const std::string& kind) const {
    return texts_.at(kind);
  }

 private:
  GoodSet() {
    std::filesystem::create_directories(dir_.path() + "/good set");
    root_ = dir_.path() + "/good set/s";
    Rng rng(606);
    const Pa2Dataset data = GeneratePa2Dataset(Pa2Scenario{}, &rng);
    WritePa2Dataset(root_, data);
    WriteOutput1(Path("output1"), data.pa1.truth);
    WriteAuxiliary(Path("auxilliary1"), data.pa1.auxiliary);
    for (const CatalogueReader& reader : CatalogueReaders()) {
      if (reader.good_text)
        dir_.Write("good set/s-" + reader.name + ".txt", reader.good_text());
      texts_[reader.name] = ReadFileToString(Path(reader.name));
    }
  }
  TempDir dir_;
  std::string root_;
  std::map<std::string, std::string> texts_;
};

// GoogleTest names allow letters, digits and '_' only ("ct-fiducials").
std::string TestName(std::string name) {
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

const CatalogueReader& ReaderNamed(const std::string& name) {
  const std::vector<CatalogueReader>& readers = CatalogueReaders();
  const auto it =
      std::find_if(readers.begin(), readers.end(),
                   [&](const CatalogueReader& r) { return r.name == name; });
  CHECK(it != readers.end()) << "no reader " << name;
  return *it;
}

bool Applies(const BadInput& bad_input, const CatalogueReader& reader) {
  return reader.counted_header ? bad_input.counted != nullptr
                               : bad_input.free_text != nullptr;
}

// The expectation of `bad_input` for `reader`, or nullopt when it does not
// apply.
std::optional<Expectation> ExpectationFor(const BadInput& bad_input,
                                          const CatalogueReader& reader,
                                          const std::string& bad_text) {
  const auto& expect =
      reader.counted_header ? bad_input.counted : bad_input.free_text;
  if (!expect) return std::nullopt;
  Expectation expectation = expect(bad_text);
  if (expectation.says == kNoDataLines) expectation.says = reader.none_found;
  return expectation;
}

// One printable line naming `path` (and the line), saying `expected.says`.
void CheckMessage(const std::string& message, const std::string& path,
                  const Expectation& expected) {
  EXPECT_THAT(
      message,
      StartsWith(expected.line == 0
                     ? path + ": "
                     : path + ":" + std::to_string(expected.line) + ": "));
  EXPECT_THAT(message, HasSubstr(expected.says));
  EXPECT_LT(message.size(), 400u) << "message too long";
  for (char c : message) {
    ASSERT_TRUE(c >= 0x20 && c < 0x7f)
        << "unprintable byte " << static_cast<int>(c) << " in: " << message;
  }
}

// The file, in a folder whose name has a space.
std::string WriteCase(const TempDir& dir, const std::string& kind,
                      const std::optional<std::string>& text) {
  std::filesystem::create_directories(dir.path() + "/my data");
  const std::string path = dir.path() + "/my data/s-" + kind + ".txt";
  if (text) dir.Write("my data/s-" + kind + ".txt", *text);
  return path;
}

struct ReaderCase {
  const CatalogueReader* reader;
  const BadInput* bad_input;
};

void PrintTo(const ReaderCase& c, std::ostream* os) {
  *os << c.reader->name << " / " << c.bad_input->name;
}

class BadInputReaderTest : public testing::TestWithParam<ReaderCase> {};

TEST_P(BadInputReaderTest, RefusedNamingFileAndLine) {
  const CatalogueReader& reader = *GetParam().reader;
  const BadInput& bad_input = *GetParam().bad_input;
  const std::optional<std::string> bad =
      bad_input.make(GoodSet::Get().Text(reader.name));
  const std::optional<Expectation> expected =
      ExpectationFor(bad_input, reader, bad.value_or(""));
  ASSERT_TRUE(expected.has_value());
  TempDir dir;
  const std::string path = WriteCase(dir, reader.name, bad);
  try {
    reader.read_and_rewrite(path);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& error) {
    CheckMessage(error.what(), path, *expected);
  }
}

std::vector<ReaderCase> AllReaderCases() {
  std::vector<ReaderCase> cases;
  for (const CatalogueReader& reader : CatalogueReaders()) {
    for (const BadInput& bad_input : BadInputs()) {
      if (Applies(bad_input, reader)) {
        cases.push_back({&reader, &bad_input});
      }
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInputReaderTest,
                         testing::ValuesIn(AllReaderCases()),
                         [](const auto& info) {
                           return TestName(info.param.reader->name + "_" +
                                           info.param.bad_input->name);
                         });

struct VariantCase {
  const CatalogueReader* reader;
  const GoodVariant* variant;
};

void PrintTo(const VariantCase& c, std::ostream* os) {
  *os << c.reader->name << " / " << c.variant->name;
}

class GoodVariantReaderTest : public testing::TestWithParam<VariantCase> {};

TEST_P(GoodVariantReaderTest, ReadsAsTheGoodFile) {
  const CatalogueReader& reader = *GetParam().reader;
  const GoodSet& good = GoodSet::Get();
  TempDir dir;
  const std::string path = WriteCase(
      dir, reader.name, GetParam().variant->make(good.Text(reader.name)));
  EXPECT_EQ(reader.read_and_rewrite(path),
            reader.read_and_rewrite(good.Path(reader.name)));
}

std::vector<VariantCase> AllVariantCases() {
  std::vector<VariantCase> cases;
  for (const CatalogueReader& reader : CatalogueReaders()) {
    for (const GoodVariant& variant : GoodVariants()) {
      cases.push_back({&reader, &variant});
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, GoodVariantReaderTest,
                         testing::ValuesIn(AllVariantCases()),
                         [](const auto& info) {
                           return TestName(info.param.reader->name + "_" +
                                           info.param.variant->name);
                         });

// A copy of the good set in "<dir>/my data/s", with file `kind` replaced by
// `text` (nullopt: removed).
std::string SetWith(const TempDir& dir, const std::string& kind,
                    const std::optional<std::string>& text) {
  for (const CatalogueReader& reader : CatalogueReaders()) {
    WriteCase(dir, reader.name, GoodSet::Get().Text(reader.name));
  }
  const std::string path = WriteCase(dir, kind, text);
  if (!text) std::filesystem::remove(path);
  return dir.path() + "/my data/s";
}

struct AppCase {
  const CatalogueApp* app;
  std::string input;  // the kind of file made bad
  const BadInput* bad_input;
};

void PrintTo(const AppCase& c, std::ostream* os) {
  *os << c.app->name << " / " << c.input << " / " << c.bad_input->name;
}

class BadInputAppTest : public testing::TestWithParam<AppCase> {};

TEST_P(BadInputAppTest, ExitsOneWithTheReadersMessageAndNoOutput) {
  const AppCase& c = GetParam();
  const CatalogueReader& reader = ReaderNamed(c.input);
  const std::optional<std::string> bad =
      c.bad_input->make(GoodSet::Get().Text(c.input));
  const std::optional<Expectation> expected =
      ExpectationFor(*c.bad_input, reader, bad.value_or(""));
  ASSERT_TRUE(expected.has_value());
  TempDir dir;
  const std::string root = SetWith(dir, c.input, bad);
  const std::string out_dir = dir.path() + "/out put";
  const CommandResult run = RunCommand(c.app->command(root, out_dir));
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_EQ(run.out, "");
  ASSERT_THAT(run.err, StartsWith("error: "));
  ASSERT_EQ(run.err.find('\n'), run.err.size() - 1) << "not one line";
  CheckMessage(run.err.substr(7, run.err.size() - 8),
               root + "-" + c.input + ".txt", *expected);
  // Nothing written, not even a temporary file.
  EXPECT_TRUE(!PathExists(out_dir) || std::filesystem::is_empty(out_dir));
}

std::vector<AppCase> AllAppCases() {
  std::vector<AppCase> cases;
  for (const CatalogueApp& app : CatalogueApps()) {
    const auto add = [&](const std::string& input, bool optional) {
      for (const BadInput& bad_input : BadInputs()) {
        // A missing optional file is no error.
        if (Applies(bad_input, ReaderNamed(input)) &&
            !(optional && bad_input.name == "missing")) {
          cases.push_back({&app, input, &bad_input});
        }
      }
    };
    for (const std::string& input : app.inputs) add(input, false);
    for (const std::string& input : app.optional_inputs) add(input, true);
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInputAppTest,
                         testing::ValuesIn(AllAppCases()),
                         [](const auto& info) {
                           return TestName(info.param.app->name + "_" +
                                           info.param.input + "_" +
                                           info.param.bad_input->name);
                         });

struct AppVariantCase {
  const CatalogueApp* app;
  const GoodVariant* variant;
};

void PrintTo(const AppVariantCase& c, std::ostream* os) {
  *os << c.app->name << " / " << c.variant->name;
}

class GoodVariantAppTest : public testing::TestWithParam<AppVariantCase> {};

// Every input of the set in the variant: the same output, byte for byte.
TEST_P(GoodVariantAppTest, GivesTheSameOutputFiles) {
  const CatalogueApp& app = *GetParam().app;
  const GoodSet& good = GoodSet::Get();
  TempDir dir;
  for (const CatalogueReader& reader : CatalogueReaders()) {
    WriteCase(dir, reader.name,
              GetParam().variant->make(good.Text(reader.name)));
  }
  const std::string expected_dir = dir.path() + "/expected";
  const std::string out_dir = dir.path() + "/out put";
  const CommandResult reference =
      RunCommand(app.command(good.root(), expected_dir));
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  const CommandResult run =
      RunCommand(app.command(dir.path() + "/my data/s", out_dir));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  if (app.output == CatalogueOutput::kExitCode) return;
  if (app.output == CatalogueOutput::kStdout) {
    const auto with_root = [](std::string text, const std::string& root) {
      for (size_t at = text.find(root); at != std::string::npos;
           at = text.find(root, at)) {
        text.replace(at, root.size(), "ROOT");
      }
      return text;
    };
    EXPECT_EQ(with_root(run.out, dir.path() + "/my data/s"),
              with_root(reference.out, good.root()));
    return;
  }
  int compared = 0;
  for (const auto& entry : std::filesystem::directory_iterator(expected_dir)) {
    const std::string name = entry.path().filename().string();
    EXPECT_EQ(ReadFileToString(out_dir + "/" + name),
              ReadFileToString(entry.path().string()))
        << name;
    ++compared;
  }
  EXPECT_GT(compared, 0);
}

std::vector<AppVariantCase> AllAppVariantCases() {
  std::vector<AppVariantCase> cases;
  for (const CatalogueApp& app : CatalogueApps()) {
    for (const GoodVariant& variant : GoodVariants()) {
      cases.push_back({&app, &variant});
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, GoodVariantAppTest,
                         testing::ValuesIn(AllAppVariantCases()),
                         [](const auto& info) {
                           return TestName(info.param.app->name + "_" +
                                           info.param.variant->name);
                         });

// Bad command lines: exit status 1, one line, nothing written.
struct BadCommand {
  std::string name;
  // The command, given a scratch folder (which must stay empty but for
  // "my data", the good set).
  std::function<std::string(const std::string& dir)> command;
  std::string says;
};

void PrintTo(const BadCommand& c, std::ostream* os) { *os << c.name; }

std::string Synth(const std::string& dir, const std::string& flags) {
  return std::string(CISCAL_SYNTH_APP) + " --out_root='" + dir +
         "/out put/s' " + flags;
}

std::string Pa1(const std::string& dir, const std::string& flags) {
  return std::string(CISCAL_PA1_APP) + " '" + dir +
         "/my data/s' --output_dir='" + dir + "/out put' " + flags;
}

const std::vector<BadCommand>& BadCommands() {
  static const std::vector<BadCommand> commands = {
      {"synth_no_out_root",
       [](const std::string&) { return std::string(CISCAL_SYNTH_APP); },
       "usage: synth_app --out_root=ROOT"},
      {"synth_missing_folder",
       [](const std::string& dir) { return Synth(dir, ""); },
       "/out put/s-calbody.txt: cannot create file"},
      {"synth_zero_frames",
       [](const std::string& dir) { return Synth(dir, "--cal_frames=0"); },
       "--cal_frames must be between 1 and 100000, got 0"},
      {"synth_too_many_frames",
       [](const std::string& dir) {
         return Synth(dir, "--pivot_frames=2000000000");
       },
       "--pivot_frames must be between 3 and 100000"},
      {"synth_negative_noise",
       [](const std::string& dir) { return Synth(dir, "--em_noise=-1"); },
       "--em_noise must be between 0 and 1000, got -1"},
      {"synth_nan_noise",
       [](const std::string& dir) { return Synth(dir, "--optical_noise=nan"); },
       "--optical_noise must be between 0 and 1000, got nan"},
      {"synth_angle_out_of_range",
       [](const std::string& dir) {
         return Synth(dir, "--pivot_angle_deg=200");
       },
       "--pivot_angle_deg must be between 0 and 180"},
      {"synth_not_a_number",
       [](const std::string& dir) { return Synth(dir, "--cal_frames=abc"); },
       "illegal value 'abc' specified for int32 flag 'cal_frames'"},
      {"synth_unknown_flag",
       [](const std::string& dir) { return Synth(dir, "--frames=3"); },
       "unknown command line flag 'frames'"},
      {"pa1_no_root",
       [](const std::string&) { return std::string(CISCAL_PA1_APP); },
       "expected one file root"},
      {"pa1_two_roots",
       [](const std::string& dir) { return Pa1(dir, "'" + dir + "/x'"); },
       "expected one file root"},
      {"pa1_unknown_registration",
       [](const std::string& dir) { return Pa1(dir, "--registration=icp"); },
       "unknown registration method \"icp\"; valid: horn, svd"},
      {"pa1_negative_min_rotation",
       [](const std::string& dir) { return Pa1(dir, "--min_rotation_deg=-1"); },
       "minimum rotation must be between 0 and 180 degrees, got -1"},
      {"pa1_root_is_a_folder",
       [](const std::string& dir) {
         return std::string(CISCAL_PA1_APP) + " '" + dir + "/my data/' " +
                "--output_dir='" + dir + "/out put'";
       },
       "/my data/-calbody.txt: cannot open file: No such file or directory"},
      {"pa1_output_dir_is_a_file",
       [](const std::string& dir) {
         return std::string(CISCAL_PA1_APP) + " '" + dir + "/my data/s' " +
                "--output_dir='" + dir + "/my data/s-calbody.txt'";
       },
       "/my data/s-calbody.txt: exists and is not a folder"},
  };
  return commands;
}

class BadCommandTest : public testing::TestWithParam<BadCommand> {};

TEST_P(BadCommandTest, ExitsOneWithOneLineAndWritesNothing) {
  TempDir dir;
  SetWith(dir, "calbody", GoodSet::Get().Text("calbody"));
  const auto before =
      std::distance(std::filesystem::recursive_directory_iterator(dir.path()),
                    std::filesystem::recursive_directory_iterator());
  const CommandResult run = RunCommand(GetParam().command(dir.path()));
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_EQ(run.out, "");
  EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << "not one line";
  EXPECT_THAT(run.err, HasSubstr(GetParam().says));
  EXPECT_EQ(
      std::distance(std::filesystem::recursive_directory_iterator(dir.path()),
                    std::filesystem::recursive_directory_iterator()),
      before)
      << "files were written";
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadCommandTest,
                         testing::ValuesIn(BadCommands()),
                         [](const auto& info) { return info.param.name; });

// ---- pose recordings ------------------------------------------

void PrintTo(const PoseBadInput& c, std::ostream* os) { *os << c.name; }

class PoseBadInputTest : public testing::TestWithParam<PoseBadInput> {};

TEST_P(PoseBadInputTest, ReaderRefusesWithFileLineAndWhatWasExpected) {
  TempDir dir;
  const std::string path = dir.Write(GetParam().file, GetParam().text);
  try {
    ReadPoseRecording(path);
    ADD_FAILURE() << "read without complaint";
  } catch (const InputError& error) {
    CheckMessage(error.what(), path, GetParam().expected);
  }
}

TEST_P(PoseBadInputTest, PivotAppExitsOneWithTheReadersMessage) {
  TempDir dir;
  const std::string path =
      dir.Write("my data " + GetParam().file, GetParam().text);
  const CommandResult run =
      RunCommand(std::string(CISCAL_PIVOT_APP) + " --poses='" + path + "'");
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_EQ(run.out, "");
  ASSERT_THAT(run.err, StartsWith("error: "));
  ASSERT_EQ(run.err.find('\n'), run.err.size() - 1) << "not one line";
  CheckMessage(run.err.substr(7, run.err.size() - 8), path,
               GetParam().expected);
}

INSTANTIATE_TEST_SUITE_P(Catalogue, PoseBadInputTest,
                         testing::ValuesIn(PoseBadInputs()),
                         [](const auto& info) { return info.param.name; });

struct PoseVariantCase {
  const PoseGoodInput* input;
  const GoodVariant* variant;
};

void PrintTo(const PoseVariantCase& c, std::ostream* os) {
  *os << c.input->name << " / " << c.variant->name;
}

class PoseGoodVariantTest : public testing::TestWithParam<PoseVariantCase> {};

// CR, CRLF, tabs, a byte order mark, blank lines, padding: the same poses,
// frame ids and skipped frames (a lone CR ends a line).
TEST_P(PoseGoodVariantTest, ReadsAsTheGoodFile) {
  TempDir dir;
  const PoseGoodInput& good = *GetParam().input;
  const PoseRecording expected =
      ReadPoseRecording(dir.Write("good-" + good.file, good.text));
  const PoseRecording read = ReadPoseRecording(
      dir.Write(good.file, GetParam().variant->make(good.text)));
  ASSERT_EQ(read.poses.size(), expected.poses.size());
  for (size_t k = 0; k < read.poses.size(); ++k) {
    EXPECT_EQ(read.poses[k].matrix(), expected.poses[k].matrix()) << k;
  }
  EXPECT_EQ(read.frame_ids, expected.frame_ids);
  EXPECT_EQ(DescribeSkipped(read), DescribeSkipped(expected));
  EXPECT_EQ(read.markers.size(), expected.markers.size());
}

std::vector<PoseVariantCase> AllPoseVariantCases() {
  std::vector<PoseVariantCase> cases;
  for (const PoseGoodInput& input : PoseGoodInputs()) {
    for (const GoodVariant& variant : GoodVariants()) {
      // Commas separate CSV fields; they are not optional there.
      if (variant.name == "points_without_commas") continue;
      cases.push_back({&input, &variant});
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, PoseGoodVariantTest,
                         testing::ValuesIn(AllPoseVariantCases()),
                         [](const auto& info) {
                           return info.param.input->name + "_" +
                                  info.param.variant->name;
                         });

}  // namespace
}  // namespace ciscal
