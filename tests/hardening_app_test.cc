// Hardening through the apps, as a careless or unlucky user
// meets it: full disks, overwritten references, long names, FIFOs, odd file
// names, flags out of range. Each test says which item it covers.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>

#include "ciscal/core/string_util.h"
#include "ciscal/core/text_reader.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

using testing::HasSubstr;
using testing::Not;

std::string Quoted(const std::string& path) { return "'" + path + "'"; }

class HardeningAppTest : public testing::Test {
 protected:
  void SetUp() override {
    root_ = dir_.path() + "/set";
    const CommandResult synth =
        RunCommand(std::string(CISCAL_SYNTH_APP) +
                   " --seed=3 --em_noise=0.1 --out_root=" + Quoted(root_));
    ASSERT_EQ(synth.exit_code, 0) << synth.output();
  }
  TempDir dir_;
  std::string root_;
};

// Item 10: an error writing stdout must not pass as success.
TEST_F(HardeningAppTest, AFullStdoutFailsTheRun) {
  for (const std::string& command :
       {std::string(CISCAL_PIVOT_APP) +
            " --empivot=" + Quoted(root_ + "-empivot.txt"),
        std::string(CISCAL_PIVOT_APP) +
            " --format=json --empivot=" + Quoted(root_ + "-empivot.txt"),
        std::string(CISCAL_PA1_APP) + " " + Quoted(root_) +
            " --output_dir=" + Quoted(dir_.path() + "/out"),
        std::string(CISCAL_COMPARE_APP) + " " + Quoted(root_) +
            " --timing_runs=1 --losses=trivial"}) {
    SCOPED_TRACE(command);
    const CommandResult run = RunCommand("{ " + command + " >/dev/full; }");
    EXPECT_EQ(run.exit_code, 1);
    EXPECT_THAT(run.err, HasSubstr("cannot write the standard output"));
  }
}

// AddressSanitizer reserves terabytes of address space: no limit possible
// (gcc defines __SANITIZE_ADDRESS__, clang reports it by __has_feature).
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CISCAL_UNDER_ASAN 1
#endif
#endif
#if !defined(__SANITIZE_ADDRESS__) && !defined(CISCAL_UNDER_ASAN)
// Item 2: an allocation failure is a one-line message and exit 1 (the joint
// model's covariance at 10^4 frames ended in an uncaught std::bad_alloc,
// exit 134). 10^5 frames in 60 MB of address space.
TEST_F(HardeningAppTest, OutOfMemoryIsAMessageNotAnAbort) {
  const std::string big = dir_.path() + "/big";
  ASSERT_EQ(RunCommand(std::string(CISCAL_SYNTH_APP) +
                       " --pivot_frames=100000 --em_noise=0.25 --out_root=" +
                       Quoted(big))
                .exit_code,
            0);
  const CommandResult run =
      RunCommand("ulimit -v 60000; " + std::string(CISCAL_PIVOT_APP) +
                 " --method=horn --empivot=" + Quoted(big + "-empivot.txt"));
  EXPECT_EQ(run.exit_code, 1) << run.output();
  EXPECT_THAT(run.err, HasSubstr("error: out of memory"));
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
}
#endif

// Item 7: a rejected frame is named by the user's own frame id (the CSV's
// Frame column, here 1000 + the row), not by its place in the recording.
TEST_F(HardeningAppTest, RejectedFramesAreNamedByTheUsersIds) {
  const std::string out = dir_.path() + "/poses";
  ASSERT_EQ(RunCommand(
                std::string(CISCAL_SYNTH_POSES_APP) +
                " --frames=30 --missing=2 --noise=0.1 --out_dir=" + Quoted(out))
                .exit_code,
            0);
  std::vector<std::string> lines =
      SplitAndTrim(ReadFileToString(out + "/pivot.csv"), '\n');
  while (!lines.empty() && lines.back().empty()) lines.pop_back();
  std::string csv = lines[0] + "\n";
  std::string slipped_id;
  for (size_t row = 1; row < lines.size(); ++row) {
    std::vector<std::string> fields = SplitAndTrim(lines[row], ',');
    fields[0] = std::to_string(1000 + std::stoi(fields[0]));
    if (row + 1 == lines.size()) {  // the last frame slips 40 mm
      ASSERT_EQ(fields[1], "OK") << lines[row];
      fields[6] = std::to_string(std::stod(fields[6]) + 40.0);
      slipped_id = fields[0];
    }
    csv += Join(fields, ",") + "\n";
  }
  dir_.Write("poses/slipped.csv", csv);
  const CommandResult run =
      RunCommand(std::string(CISCAL_PIVOT_APP) +
                 " --format=json --poses=" + Quoted(out + "/slipped.csv"));
  ASSERT_EQ(run.exit_code, 0) << run.output();
  EXPECT_THAT(run.out,
              HasSubstr("\"rejected_frame_ids\": [\"" + slipped_id + "\"]"));
  const CommandResult text =
      RunCommand(std::string(CISCAL_PIVOT_APP) +
                 " --poses=" + Quoted(out + "/slipped.csv"));
  EXPECT_THAT(text.out, HasSubstr("rejected 1: " + slipped_id + ";"));
}

// Item 9: the course's expected output is a reference, never an output.
TEST_F(HardeningAppTest, Pa1AppNeverOverwritesItsReference) {
  const std::string expected = ReadFileToString(root_ + "-output1.txt");
  const CommandResult run =
      RunCommand(std::string(CISCAL_PA1_APP) + " " + Quoted(root_) +
                 " --output_dir=" + Quoted(dir_.path()));
  EXPECT_EQ(run.exit_code, 1) << run.output();
  EXPECT_THAT(run.err, HasSubstr("would overwrite"));
  EXPECT_EQ(ReadFileToString(root_ + "-output1.txt"), expected);
  // The same folder written another way (./, a symlink) is the same file.
  std::filesystem::create_directory_symlink(dir_.path(), dir_.path() + "/link");
  EXPECT_EQ(RunCommand(std::string(CISCAL_PA1_APP) + " " + Quoted(root_) +
                       " --output_dir=" + Quoted(dir_.path() + "/link/."))
                .exit_code,
            1);
  EXPECT_EQ(ReadFileToString(root_ + "-output1.txt"), expected);
}

// Item 11: a 235-character data set name (the temporary used to be the
// name plus ".tmp.XXXXXX", beyond the 255 bytes a name may have).
TEST_F(HardeningAppTest, ALongDataSetNameWorks) {
  const std::string long_root = dir_.path() + "/" + std::string(235, 'r');
  const CommandResult synth = RunCommand(std::string(CISCAL_SYNTH_APP) +
                                         " --out_root=" + Quoted(long_root));
  ASSERT_EQ(synth.exit_code, 0) << synth.output();
  const CommandResult run =
      RunCommand(std::string(CISCAL_PA1_APP) + " " + Quoted(long_root) +
                 " --output_dir=" + Quoted(dir_.path() + "/out"));
  EXPECT_EQ(run.exit_code, 0) << run.output();
  EXPECT_TRUE(PathExists(dir_.path() + "/out/" + std::string(235, 'r') +
                         "-output1.txt"));
}

// Item 11: the synthetic writers write their sets all or none; a target in
// the way of the last file fails the run before any file of the set appears.
TEST_F(HardeningAppTest, SyntheticSetsAreWrittenAllOrNone) {
  TempDir out;
  const std::string root = out.path() + "/s";
  std::filesystem::create_directory(root + "-auxilliary1.txt");
  const CommandResult synth =
      RunCommand(std::string(CISCAL_SYNTH_APP) + " --out_root=" + Quoted(root));
  EXPECT_EQ(synth.exit_code, 1) << synth.output();
  EXPECT_THAT(synth.err, HasSubstr("s-auxilliary1.txt: cannot write file"));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(out.path()),
                          std::filesystem::directory_iterator()),
            1);

  const std::string poses = out.path() + "/poses";
  std::filesystem::create_directories(poses + "/pivot.csv");
  const CommandResult synth_poses = RunCommand(
      std::string(CISCAL_SYNTH_POSES_APP) + " --out_dir=" + Quoted(poses));
  EXPECT_EQ(synth_poses.exit_code, 1) << synth_poses.output();
  EXPECT_THAT(synth_poses.err, HasSubstr("pivot.csv: cannot write file"));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(poses),
                          std::filesystem::directory_iterator()),
            1);
}

// Item 12: a writer refuses a name its reader would refuse, before writing
// anything.
TEST_F(HardeningAppTest, WritersRefuseNamesTheirReadersRefuse) {
  TempDir out;
  const CommandResult comma =
      RunCommand(std::string(CISCAL_SYNTH_APP) +
                 " --out_root=" + Quoted(out.path() + "/a,b"));
  EXPECT_EQ(comma.exit_code, 1);
  EXPECT_THAT(comma.err, HasSubstr("comma"));
  EXPECT_TRUE(std::filesystem::is_empty(out.path()));
}

// Item 12: a FIFO is refused at once (it blocked open() forever).
TEST_F(HardeningAppTest, AFifoIsRefusedAtOnce) {
  const std::string fifo = dir_.path() + "/pipe-empivot.txt";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const CommandResult run =
      RunCommand("timeout 20 " + std::string(CISCAL_PIVOT_APP) +
                 " --empivot=" + Quoted(fifo));
  EXPECT_EQ(run.exit_code, 1) << "124: still blocked after 20 s";
  EXPECT_THAT(run.err, HasSubstr("is not a regular file (a FIFO)"));
}

// Items 8, 12: file names reach the terminal escaped and JSON stays valid
// UTF-8 with full precision.
TEST_F(HardeningAppTest, OddFileNamesAreEscapedAndJsonIsValidUtf8) {
  const std::string odd = dir_.path() + "/caf\xE9 \x1b[31m-empivot.txt";
  std::filesystem::copy_file(root_ + "-empivot.txt", odd);
  const CommandResult run =
      RunCommand(std::string(CISCAL_PIVOT_APP) +
                 " --method=horn --format=json --empivot=" + Quoted(odd));
  ASSERT_EQ(run.exit_code, 0) << run.output();
  EXPECT_THAT(run.out, HasSubstr("caf\\\\xE9 \\u001B[31m-empivot.txt"));
  EXPECT_THAT(run.out, Not(HasSubstr("\x1b")));
  EXPECT_THAT(run.out, Not(HasSubstr("\xE9")));
  // Full precision: 17 significant digits where a double needs them.
  EXPECT_THAT(run.out,
              testing::ContainsRegex("\"post\": \\[-?[0-9]+\\.[0-9]{10,}"));
  // A message naming a missing file with a newline in its name.
  const CommandResult missing =
      RunCommand(std::string(CISCAL_PIVOT_APP) +
                 " --empivot=" + Quoted(dir_.path() + "/a\nb"));
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_THAT(missing.err, HasSubstr("a\\x0Ab"));
  EXPECT_EQ(std::count(missing.err.begin(), missing.err.end(), '\n'), 1)
      << missing.err;
}

// Item 13: every flag is validated with a clear message, exit 1, no abort.
TEST_F(HardeningAppTest, FlagsOutOfRangeAreRefusedWithAMessage) {
  const std::string empivot = " --empivot=" + Quoted(root_ + "-empivot.txt");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {std::string(CISCAL_PIVOT_APP) + empivot + " --noise_sigma=nan",
       "noise sigma"},
      {std::string(CISCAL_PIVOT_APP) + empivot + " --noise_sigma=inf",
       "noise sigma"},
      {std::string(CISCAL_PIVOT_APP) + empivot + " --noise_sigma=1e200",
       "noise sigma"},
      {std::string(CISCAL_PIVOT_APP) + empivot + " --min_rotation_deg=nan",
       "minimum rotation"},
      {std::string(CISCAL_PA1_APP) + " " + Quoted(root_) +
           " --min_rotation_deg=nan --output_dir=" + Quoted(dir_.path() + "/o"),
       "minimum rotation"},
      {std::string(CISCAL_COMPARE_APP) + " " + Quoted(root_) +
           " --timing_runs=1 --losses=trivial,hubber",
       "hubber"},
      {std::string(CISCAL_SYNTH_POSES_APP) +
           " --frames=2000000000 --out_dir=" + Quoted(dir_.path() + "/p"),
       "--frames"},
      {std::string(CISCAL_SYNTH_POSES_APP) + " --out_dir=/proc/ciscal/p",
       "/proc/ciscal"},
      {std::string(CISCAL_SYNTH_POSES_APP) +
           " --noise=nan --out_dir=" + Quoted(dir_.path() + "/p"),
       "--noise"},
      {std::string(CISCAL_SYNTH_APP) +
           " --em_noise=inf --out_root=" + Quoted(dir_.path() + "/p"),
       "--em_noise"},
      {std::string(CISCAL_PIVOT_APP) + empivot + " --loss_scale=nan",
       "loss scale"},
      // These aborted with a core dump, or were taken silently (NaN).
      {std::string(CISCAL_PIVOT_APP) + empivot + " --tracker_accuracy_mm=1e60",
       "tracker accuracy must be between 0 and 100 mm"},
      {std::string(CISCAL_PIVOT_APP) + empivot + " --tracker_accuracy_mm=nan",
       "tracker accuracy must be between 0 and 100 mm"},
      {std::string(CISCAL_PIVOT_APP) + empivot +
           " --tracker_correlation_mm=1e-100",
       "correlation length must be between 1 and 1e6 mm"},
      {std::string(CISCAL_COMPARE_APP) + " " + Quoted(root_) +
           " --timing_runs=2000000000",
       "--timing_runs"},
      {std::string(CISCAL_SYNTH_LANDMARKS_APP) +
           " --slip_mm=nan --out_dir=" + Quoted(dir_.path() + "/p"),
       "--slip_mm"},
  };
  for (const auto& [command, names] : cases) {
    SCOPED_TRACE(command);
    const CommandResult run = RunCommand("timeout 60 " + command);
    EXPECT_EQ(run.exit_code, 1) << run.output();
    EXPECT_THAT(run.err, HasSubstr(names));
    EXPECT_THAT(run.err, Not(HasSubstr("Check failed")));
  }
  EXPECT_FALSE(PathExists(dir_.path() + "/p"));
}

// A recording pivot calibration refuses (too little rotation) is written,
// and the summary says why: it used to write all four files, then exit 1.
TEST_F(HardeningAppTest, ARecordingWithTooLittleRotationIsWrittenWithoutError) {
  const CommandResult run = RunCommand(
      std::string(CISCAL_SYNTH_POSES_APP) +
      " --pivot_angle_deg=0 --out_dir=" + Quoted(dir_.path() + "/p"));
  EXPECT_EQ(run.exit_code, 0) << run.output();
  EXPECT_THAT(run.out, HasSubstr("algebraic pivot refuses it (too little "
                                 "rotation"));
  EXPECT_TRUE(PathExists(dir_.path() + "/p/pivot.igs.mha"));
}

}  // namespace
}  // namespace ciscal
