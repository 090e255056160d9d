#include "ciscal/core/pose_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "ciscal/core/error.h"
#include "ciscal/sim/synthetic.h"
#include "ciscal/solvers/pivot/pivot_algebraic.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

using testing::HasSubstr;
using testing::ThrowsMessage;

// A rigid matrix's rows as text, 4 lines.
constexpr char kIdentityRows[] = "1 0 0 10\n0 1 0 20\n0 0 1 30\n0 0 0 1\n";
// A rotation by 90 degrees about z, translated; 16 numbers on one line.
constexpr char kRotatedLine[] = "0 -1 0 1 1 0 0 2 0 0 1 3 0 0 0 1";

SyntheticPivot MakeSyntheticPivot(uint64_t seed) {
  Rng rng(seed);
  PivotScenario scenario;
  scenario.num_frames = 15;
  return GeneratePivotRecording(scenario, &rng);
}

double MaxPoseDifference(const Rigid3& a, const Rigid3& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

// ---- matrices ---------------------------------------------------------------

TEST(PoseMatrices, ReadsFourRowAndSixteenNumberMatricesWithComments) {
  TempDir dir;
  const std::string path = dir.Write(
      "poses.txt", std::string("# saved by a script\n") + kIdentityRows + "\n" +
                       kRotatedLine + "  # second\n");
  const PoseRecording rec = ReadPoseMatrices(path);
  ASSERT_EQ(rec.poses.size(), 2u);
  EXPECT_EQ(rec.format, PoseFormat::kMatrices);
  EXPECT_EQ(rec.frame_indices, (std::vector<int>{0, 1}));
  EXPECT_TRUE(rec.skipped.empty());
  EXPECT_TRUE(rec.tracking_error_mm.empty());
  EXPECT_LT((rec.poses[0].translation() - Vec3(10, 20, 30)).norm(), 1e-12);
  EXPECT_LT((rec.poses[1] * Vec3(1, 0, 0) - Vec3(1, 3, 3)).norm(), 1e-12);
}

TEST(PoseMatrices, AcceptsCrlf) {
  TempDir dir;
  const std::string path =
      dir.Write("crlf.txt", "1 0 0 10\r\n0 1 0 20\r\n0 0 1 30\r\n0 0 0 1\r\n");
  EXPECT_LT(
      (ReadPoseMatrices(path).poses.at(0).translation() - Vec3(10, 20, 30))
          .norm(),
      1e-12);
}

TEST(PoseMatrices, FolderIsReadInNameOrderSkippingHiddenFiles) {
  TempDir dir;
  const std::filesystem::path folder =
      std::filesystem::path(dir.path()) / "frames";
  std::filesystem::create_directory(folder);
  const SyntheticPivot truth = MakeSyntheticPivot(11);
  // Written in reverse order: the reader must sort by name.
  for (int k = static_cast<int>(truth.poses.size()) - 1; k >= 0; --k) {
    char name[32];
    std::snprintf(name, sizeof(name), "frames/%04d.txt", k);
    WritePoseMatrices(dir.path() + "/" + name,
                      MakePoseRecording({truth.poses[k]}));
  }
  dir.Write("frames/.DS_Store", "not a matrix");
  const PoseRecording rec = ReadPoseRecording(folder.string());
  ASSERT_EQ(rec.poses.size(), truth.poses.size());
  for (size_t k = 0; k < rec.poses.size(); ++k) {
    EXPECT_EQ(rec.frame_indices[k], static_cast<int>(k));
    EXPECT_LT(MaxPoseDifference(rec.poses[k], truth.poses[k]), 1e-8);
  }
}

TEST(PoseMatrices, EmptyFolderIsRefused) {
  TempDir dir;
  EXPECT_THAT([&] { ReadPoseMatrices(dir.path()); },
              ThrowsMessage<InputError>(HasSubstr("the folder holds no file")));
}

TEST(PoseMatrices, FolderErrorNamesTheFile) {
  TempDir dir;
  dir.Write("0001.txt", kIdentityRows);
  const std::string bad = dir.Write("0002.txt", "1 0 0 0\n0 1 0 0\n");
  EXPECT_THAT([&] { ReadPoseMatrices(dir.path()); },
              ThrowsMessage<InputError>(
                  HasSubstr(bad + ":2: matrix 1 ends after 2 of its 4 rows")));
}

// A malformed file, read by the reader its name selects.
struct MalformedCase {
  const char* name;
  const char* file;
  const char* content;
  const char* message;  // expected after "path:"
};

class MalformedPoseFile : public testing::TestWithParam<MalformedCase> {};

TEST_P(MalformedPoseFile, FailsWithFileLineAndWhatWasExpected) {
  TempDir dir;
  const std::string path = dir.Write(GetParam().file, GetParam().content);
  EXPECT_THAT(
      [&] { ReadPoseRecording(path); },
      ThrowsMessage<InputError>(HasSubstr(path + ":" + GetParam().message)));
}

std::string CaseName(const testing::TestParamInfo<MalformedCase>& info) {
  return info.param.name;
}

INSTANTIATE_TEST_SUITE_P(
    PoseMatrices, MalformedPoseFile,
    testing::Values(
        MalformedCase{"Truncated", "m.txt", "1 0 0 0\n0 1 0 0\n0 0 1 0\n",
                      "3: matrix 1 ends after 3 of its 4 rows (truncated?)"},
        MalformedCase{"NotANumber", "m.txt", "1 0 0 0\n0 1 x 0\n",
                      "2: expected a finite number (row 2 of matrix 1 of the "
                      "file), found \"x\""},
        MalformedCase{"WrongRowLength", "m.txt", "1 0 0 0\n0 1 0\n",
                      "2: expected 4 numbers (row 2 of matrix 1 of the file), "
                      "found 3"},
        MalformedCase{"Scaled", "m.txt",
                      "1.1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n",
                      "4: matrix 1 of the file (ending here) is not a rigid "
                      "transform: the rotation part is not orthonormal"},
        MalformedCase{"Reflection", "m.txt",
                      "-1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n",
                      "4: matrix 1 of the file (ending here) is not a rigid "
                      "transform: the rotation part has determinant -1"},
        MalformedCase{"BadLastRow", "m.txt",
                      "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 1 1\n",
                      "4: matrix 1 of the file (ending here) is not a rigid "
                      "transform: the last row is \"0 0 1 1\", expected 0 0 0 "
                      "1"},
        MalformedCase{"Empty", "m.txt", "# nothing\n\n",
                      "2: no matrix in the file; expected 4 rows of 4 "
                      "numbers"}),
    CaseName);

TEST(PoseMatrices, SlightlyRoundedRotationIsAcceptedAndMadeExact) {
  TempDir dir;
  // cos/sin of 30 degrees printed with 4 decimals.
  const std::string path =
      dir.Write("rounded.txt",
                "0.8660 -0.5000 0 0\n0.5000 0.8660 0 0\n0 0 1 0\n0 0 0 1\n");
  const Eigen::Matrix3d r = ReadPoseMatrices(path).poses.at(0).linear();
  EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(std::atan2(r(1, 0), r(0, 0)), M_PI / 6, 1e-4);
}

// ---- PLUS -------------------------------------------------------------------

std::string PlusFrame(int frame, const std::string& name,
                      const std::string& matrix, const std::string& status) {
  char prefix[32];
  std::snprintf(prefix, sizeof(prefix), "Seq_Frame%04d_", frame);
  std::string text =
      std::string(prefix) + "Timestamp = " + std::to_string(frame * 0.1) + "\n";
  if (!matrix.empty()) text += prefix + name + "Transform = " + matrix + "\n";
  if (!status.empty()) {
    text += prefix + name + "TransformStatus = " + status + "\n";
  }
  return text;
}

constexpr char kPlusHead[] = "ObjectType = Image\nNDims = 3\nDimSize = 0 0 3\n";
constexpr char kIdentityLine[] = "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1";
// A translation: a pose a tracker could report (an exact identity is the
// placeholder PLUS writes for a frame without a pose).
constexpr char kShiftedLine[] = "1 0 0 5 0 1 0 6 0 0 1 7 0 0 0 1";

TEST(PlusSequence, SkipsFramesWhoseStatusIsNotOkAndCountsThem) {
  TempDir dir;
  const std::string path = dir.Write(
      "rec.igs.mha",
      std::string(kPlusHead) +
          PlusFrame(0, "StylusToReference", kRotatedLine, "OK") +
          PlusFrame(1, "StylusToReference", kIdentityLine, "MISSING") +
          PlusFrame(2, "StylusToReference", kShiftedLine, "OK") +
          PlusFrame(3, "StylusToReference", kIdentityLine, "INVALID") +
          PlusFrame(4, "StylusToReference", kIdentityLine, "MISSING") +
          "ElementDataFile = LOCAL\n");
  const PoseRecording rec = ReadPoseRecording(path);
  EXPECT_EQ(rec.format, PoseFormat::kPlus);
  EXPECT_EQ(rec.transform_name, "StylusToReference");
  EXPECT_EQ(rec.frame_indices, (std::vector<int>{0, 2}));
  ASSERT_EQ(rec.skipped.size(), 3u);
  EXPECT_EQ(rec.skipped[0].frame_index, 1);
  EXPECT_EQ(rec.skipped[1].reason, "TransformStatus INVALID");
  EXPECT_EQ(DescribeSkipped(rec),
            "3 of 5 frames skipped: 1 TransformStatus INVALID, 2 "
            "TransformStatus MISSING");
  EXPECT_LT((rec.poses[0] * Vec3(1, 0, 0) - Vec3(1, 3, 3)).norm(), 1e-12);
}

TEST(PlusSequence, ChoosesTheTransformByNameAndListsTheAvailableOnes) {
  TempDir dir;
  const std::string path = dir.Write(
      "two.mha", std::string(kPlusHead) +
                     PlusFrame(0, "StylusToTracker", kRotatedLine, "OK") +
                     PlusFrame(0, "ReferenceToTracker", kShiftedLine, "OK") +
                     PlusFrame(1, "StylusToTracker", kShiftedLine, "OK") +
                     "ElementDataFile = LOCAL\n");
  // Frame 1 has no ReferenceToTracker field at all: skipped, not an error.
  const PoseRecording reference =
      ReadPlusSequence(path, "ReferenceToTrackerTransform");
  EXPECT_EQ(reference.poses.size(), 1u);
  EXPECT_EQ(DescribeSkipped(reference),
            "1 of 2 frames skipped: 1 no ReferenceToTrackerTransform");
  EXPECT_EQ(ReadPlusSequence(path, "StylusToTracker").poses.size(), 2u);
  EXPECT_THAT([&] { ReadPlusSequence(path, ""); },
              ThrowsMessage<InputError>(HasSubstr(
                  path + ": the file holds 2 transforms (ReferenceToTracker, "
                         "StylusToTracker); choose one")));
  EXPECT_THAT([&] { ReadPlusSequence(path, "NeedleToReference"); },
              ThrowsMessage<InputError>(HasSubstr(
                  path + ": no transform named \"NeedleToReference\"; the file "
                         "holds ReferenceToTracker, StylusToTracker, and no "
                         "chain of them leads from Needle to Reference")));
  EXPECT_THAT([&] { ReadPlusSequence(path, "Stylus"); },
              ThrowsMessage<InputError>(
                  HasSubstr("(and the name is not <From>To<To>)")));
}

TEST(PlusSequence, ReadsOnlyTheCrlfHeaderBeforeBinaryImageData) {
  TempDir dir;
  std::string header = std::string(kPlusHead) +
                       PlusFrame(0, "ProbeToTracker", kRotatedLine, "OK") +
                       PlusFrame(1, "ProbeToTracker", kShiftedLine, "OK") +
                       "ElementDataFile = LOCAL\n";
  std::string content;
  for (char c : header)
    content += c == '\n' ? std::string("\r\n") : std::string(1, c);
  content += std::string("\0\x01\xFF\n\0 = junk", 13);
  const std::string path = dir.Write("image.mha", content);
  const PoseRecording rec = ReadPlusSequence(path, "");
  EXPECT_EQ(rec.transform_name, "ProbeToTracker");
  ASSERT_EQ(rec.poses.size(), 2u);
  EXPECT_LT((rec.poses[0] * Vec3(1, 0, 0) - Vec3(1, 3, 3)).norm(), 1e-12);
}

TEST(PlusSequence, ReadsNrrdHeaders) {
  TempDir dir;
  std::string content =
      "NRRD0004\n# Complete NRRD file format specification at:\n"
      "type: unsigned char\ndimension: 3\nsizes: 0 0 2\n"
      "Seq_Frame0000_StylusToReferenceTransform:=" +
      std::string(kRotatedLine) +
      "\nSeq_Frame0000_StylusToReferenceTransformStatus:=OK\n"
      "Seq_Frame0001_StylusToReferenceTransform:=" +
      kIdentityLine +
      "\nSeq_Frame0001_StylusToReferenceTransformStatus:=OUT_OF_VIEW\n\n";
  content += std::string("\0\0binary", 8);
  const std::string path = dir.Write("seq.nrrd", content);
  const PoseRecording rec = ReadPoseRecording(path);
  EXPECT_EQ(rec.poses.size(), 1u);
  EXPECT_EQ(DescribeSkipped(rec),
            "1 of 2 frames skipped: 1 TransformStatus OUT_OF_VIEW");
}

TEST(PlusSequence, MalformedFieldsFailAtTheirLine) {
  const std::string head = std::string(kPlusHead);  // 3 lines
  const auto parse = [&](const std::string& frames) {
    return ParsePlusSequenceHeader("rec.mha", head + frames, "");
  };
  EXPECT_THAT(
      [&] {
        parse(PlusFrame(0, "AToB", "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0", "OK"));
      },
      ThrowsMessage<InputError>(HasSubstr(
          "rec.mha:5: expected 16 numbers (AToBTransform, a 4x4 matrix "
          "row-major), found 15")));
  EXPECT_THAT(
      [&] {
        parse(PlusFrame(0, "AToB", "1 0 0 0 0 1 0 0 0 0 1 0 0 0 1 1", ""));
      },
      ThrowsMessage<InputError>(
          HasSubstr("rec.mha:5: not a rigid transform: the last row")));
  EXPECT_THAT(
      [&] {
        parse(PlusFrame(0, "AToB", "2 0 0 0 0 2 0 0 0 0 2 0 0 0 0 1", ""));
      },
      ThrowsMessage<InputError>(HasSubstr(
          "rec.mha:5: not a rigid transform: the rotation part is not "
          "orthonormal")));
  EXPECT_THAT(
      [&] {
        parse(PlusFrame(0, "AToB", "1 0 0 0 0 1 0 0 0 0 1 nan 0 0 0 1", ""));
      },
      ThrowsMessage<InputError>(HasSubstr(
          "rec.mha:5: expected a finite number (AToBTransform), found "
          "\"nan\"")));
  EXPECT_THAT([&] { parse(PlusFrame(0, "AToB", "", "OK")); },
              ThrowsMessage<InputError>(HasSubstr(
                  "rec.mha:5: frame 0 has status OK but no AToBTransform")));
  EXPECT_THAT([&] { parse("Seq_Frame00x1_AToBTransform = 1\n"); },
              ThrowsMessage<InputError>(HasSubstr(
                  "rec.mha:4: expected a key Seq_FrameNNNN_<field>")));
  EXPECT_THAT([&] { parse("NoEqualsSign\n"); },
              ThrowsMessage<InputError>(
                  HasSubstr("rec.mha:4: expected \"Key = value\"")));
  EXPECT_THAT([&] { parse("Offset = 0 0 0\n"); },
              ThrowsMessage<InputError>(HasSubstr(
                  "rec.mha: no Seq_FrameNNNN_<From>To<To>Transform field")));
}

// A lone CR ends a line as LF and CRLF do. Before, the
// MISSING status after a CR was swallowed and the identity placeholder used.
TEST(PlusSequence, LoneCrEndsALineAsLfAndCrlfDo) {
  const std::string lf =
      std::string(kPlusHead) +
      PlusFrame(0, "StylusToReference", kRotatedLine, "OK") +
      PlusFrame(1, "StylusToReference", kIdentityLine, "MISSING") +
      PlusFrame(2, "StylusToReference", kShiftedLine, "OK") +
      "ElementDataFile = LOCAL\n";
  std::string cr = lf, crlf, mixed = lf;
  for (char& c : cr) c = c == '\n' ? '\r' : c;
  for (char c : lf) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  // Only the line before frame 1's status ends with a lone CR.
  mixed[mixed.find("\nSeq_Frame0001_StylusToReferenceTransformStatus")] = '\r';
  for (const std::string& text :
       std::vector<std::string>{lf, cr, crlf, mixed}) {
    const PoseRecording rec = ParsePlusSequenceHeader("rec.mha", text, "");
    EXPECT_EQ(rec.frame_indices, (std::vector<int>{0, 2}));
    EXPECT_EQ(DescribeSkipped(rec),
              "1 of 3 frames skipped: 1 TransformStatus MISSING");
    EXPECT_TRUE(rec.notes.empty());
  }
  // A CR-only file whose line 4 is malformed is refused at line 4.
  std::string bad = std::string(kPlusHead) + "NoEqualsSign\n";
  for (char& c : bad) c = c == '\n' ? '\r' : c;
  EXPECT_THAT([&] { ParsePlusSequenceHeader("rec.mha", bad, ""); },
              ThrowsMessage<InputError>(
                  HasSubstr("rec.mha:4: expected \"Key = value\"")));
}

// Placeholders never enter a fit unnoticed: PLUS's identity for a frame
// without a pose is skipped and counted, even without a status field, and a
// file without status fields says so.
TEST(PlusSequence, IdentityPlaceholdersAndMissingStatusFieldsAreReported) {
  const PoseRecording rec = ParsePlusSequenceHeader(
      "old.mha",
      std::string(kPlusHead) +
          PlusFrame(0, "StylusToReference", kRotatedLine, "") +
          PlusFrame(1, "StylusToReference", kIdentityLine, "") +
          PlusFrame(2, "StylusToReference", kShiftedLine, ""),
      "");
  EXPECT_EQ(rec.frame_ids, (std::vector<std::string>{"0", "2"}));
  EXPECT_EQ(DescribeSkipped(rec),
            "1 of 3 frames skipped: 1 identity placeholder "
            "StylusToReferenceTransform");
  EXPECT_EQ(rec.skipped.at(0).frame_id, "1");
  ASSERT_EQ(rec.notes.size(), 1u);
  EXPECT_THAT(rec.notes[0],
              HasSubstr("2 of 3 frames have no TransformStatus field"));
}

// A header longer than the reader's limit is refused, not
// cut (before, the frames past 256 MiB were silently dropped).
TEST(PlusSequence, HeaderLongerThanTheLimitIsRefusedNotCut) {
  TempDir dir;
  std::string header = std::string(kPlusHead);
  for (int frame = 0; frame < 40; ++frame) {
    header += PlusFrame(frame, "StylusToReference", kShiftedLine, "OK");
  }
  const std::string path =
      dir.Write("long.mha", header + "ElementDataFile = LOCAL\n");
  EXPECT_EQ(ReadPlusSequence(path, "", header.size() + 100).poses.size(), 40u);
  EXPECT_THAT(
      [&] { ReadPlusSequence(path, "", header.size() / 2); },
      ThrowsMessage<InputError>(HasSubstr(
          path + ": the header does not end within the first " +
          std::to_string(header.size() / 2) +
          " bytes (no ElementDataFile line there); a longer header is not "
          "read")));
  // Image data past the limit is fine: the header ends before it.
  const std::string image =
      dir.Write("image.mha", header + "ElementDataFile = LOCAL\n" +
                                 std::string(header.size(), '\xAB'));
  EXPECT_EQ(ReadPlusSequence(image, "", header.size() + 100).poses.size(), 40u);
}

TEST(PlusSequence, MissingFileIsAnInputError) {
  EXPECT_THAT([] { ReadPlusSequence("/nonexistent/rec.mha", ""); },
              ThrowsMessage<InputError>(
                  HasSubstr("/nonexistent/rec.mha: cannot open file")));
}

// ---- CSV --------------------------------------------------------------------

TEST(PoseCsv, FindsColumnsInAnyOrderAndCaseAndHonoursErrorAndState) {
  TempDir dir;
  // 90 degrees about z: (w, x, y, z) = (cos 45, 0, 0, sin 45).
  const std::string path =
      dir.Write("ndi.csv",
                "Frame,Port,State,tz,TX,Ty,q0,QX,Qy,QZ,RMS Error,Markers\r\n"
                "1,A,OK,3,1,2,0.70710678,0,0,0.70710678,0.12,4\r\n"
                "2,A,Missing,0,0,0,0,0,0,0,0,0\r\n"
                "3,A,OK,,,,,,,,,\r\n"
                "\r\n"
                "4,A,Partially Out of Volume,30,10,20,1,0,0,0,0.3,3\r\n");
  const PoseRecording rec = ReadPoseRecording(path);
  EXPECT_EQ(rec.format, PoseFormat::kCsv);
  ASSERT_EQ(rec.poses.size(), 2u);
  EXPECT_EQ(rec.frame_indices, (std::vector<int>{0, 3}));
  EXPECT_EQ(rec.tracking_error_mm, (std::vector<double>{0.12, 0.3}));
  EXPECT_LT((rec.poses[0] * Vec3(1, 0, 0) - Vec3(1, 3, 3)).norm(), 1e-7);
  EXPECT_LT((rec.poses[1].translation() - Vec3(10, 20, 30)).norm(), 1e-12);
  EXPECT_EQ(DescribeSkipped(rec),
            "2 of 4 frames skipped: 1 State Missing, 1 empty pose fields");
}

TEST(PoseCsv, WithoutOptionalColumnsEveryRowIsAPose) {
  TempDir dir;
  const std::string path = dir.Write(
      "plain.csv", "Tx,Ty,Tz,Q0,Qx,Qy,Qz\n1,2,3,1,0,0,0\n4,5,6,0,1,0,0\n");
  const PoseRecording rec = ReadPoseCsv(path);
  EXPECT_EQ(rec.poses.size(), 2u);
  EXPECT_TRUE(rec.tracking_error_mm.empty());
  EXPECT_LT((rec.poses[1] * Vec3(0, 1, 0) - Vec3(4, 4, 6)).norm(), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(
    PoseCsv, MalformedPoseFile,
    testing::Values(
        MalformedCase{"MissingColumns", "c.csv", "Tx,Ty,Tz,Qx,Qy,Error\n",
                      "1: the header row has no column Q0, Qz; expected Tx, "
                      "Ty, Tz, Q0, Qx, Qy, Qz"},
        MalformedCase{"DuplicateColumn", "c.csv", "Tx,Ty,Tz,Q0,Qx,Qy,Qz,Tx\n",
                      "1: column \"Tx\" appears twice (columns 1 and 8)"},
        MalformedCase{"Empty", "c.csv", "", "1: expected a header row"},
        MalformedCase{"NoRows", "c.csv", "Tx,Ty,Tz,Q0,Qx,Qy,Qz\n\n",
                      "2: expected pose rows after the header row"},
        MalformedCase{"ShortRow", "c.csv",
                      "Tx,Ty,Tz,Q0,Qx,Qy,Qz\n1,2,3,1,0,0\n",
                      "2: expected at least 7 comma-separated fields (up to "
                      "column \"Qz\"), found 6"},
        MalformedCase{"NotANumber", "c.csv",
                      "Tx,Ty,Tz,Q0,Qx,Qy,Qz\n1,2,3,1,0,0,0\n1,2,abc,1,0,0,0\n",
                      "3: expected a number in column Tz, found \"abc\""},
        MalformedCase{"PartlyEmpty", "c.csv",
                      "Tx,Ty,Tz,Q0,Qx,Qy,Qz\n1,2,3,,0,0,0\n",
                      "2: expected a number in column Q0, found an empty "
                      "field while other pose fields are filled"},
        MalformedCase{"QuaternionNorm", "c.csv",
                      "Tx,Ty,Tz,Q0,Qx,Qy,Qz\n1,2,3,0.9,0,0,0\n",
                      "2: not a rigid rotation: the quaternion (Q0, Qx, Qy, "
                      "Qz) has norm 0.9, expected 1"},
        MalformedCase{"BadError", "c.csv",
                      "Tx,Ty,Tz,Q0,Qx,Qy,Qz,Error\n1,2,3,1,0,0,0,-1\n",
                      "2: expected a non-negative number in column "
                      "\"Error\", found \"-1\""}),
    CaseName);

// "1,0,0,0,0,0,0" in state "Out of Volume" is a
// placeholder, not a pose; the Frame column names the frames.
TEST(PoseCsv, PlaceholderRowsAreSkippedAndFramesKeepTheirIds) {
  TempDir dir;
  const std::string path =
      dir.Write("ndi.csv",
                "Frame,State,Q0,Qx,Qy,Qz,Tx,Ty,Tz\n"
                "1001,OK,1,0,0,0,10,20,30\n"
                "1002,Out of Volume,1,0,0,0,0,0,0\n"
                "1003,Partially Out of Volume,0,1,0,0,10,20,30\n"
                "1004,,1,0,0,0,0,0,0\n"
                "1005,Too Few Markers,0,1,0,0,10,20,30\n");
  const PoseRecording rec = ReadPoseCsv(path);
  EXPECT_EQ(rec.frame_ids, (std::vector<std::string>{"1001", "1003"}));
  EXPECT_EQ(DescribeSkipped(rec),
            "3 of 5 frames skipped: 1 State Out of Volume, 1 State Too Few "
            "Markers, 1 identity placeholder");
  ASSERT_EQ(rec.skipped.size(), 3u);
  EXPECT_EQ(rec.skipped[0].frame_id, "1002");
  EXPECT_EQ(rec.skipped[1].frame_id, "1004");
}

TEST(PoseMatrices, FolderFramesAreNamedByTheirFilesAndPlaceholdersSkipped) {
  TempDir dir;
  dir.Write("1378476416922755200.txt", kIdentityRows);
  dir.Write("1378476416967758000.txt", "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n");
  dir.Write("1378476417016760800.txt",
            std::string(kRotatedLine) + "\n" + kIdentityRows);
  const PoseRecording rec = ReadPoseMatrices(dir.path());
  EXPECT_EQ(rec.frame_ids, (std::vector<std::string>{"1378476416922755200",
                                                     "1378476417016760800#1",
                                                     "1378476417016760800#2"}));
  EXPECT_EQ(rec.frame_indices, (std::vector<int>{0, 2, 3}));
  ASSERT_EQ(rec.skipped.size(), 1u);
  EXPECT_EQ(rec.skipped[0].frame_id, "1378476416967758000");
  EXPECT_EQ(rec.skipped[0].reason, "identity placeholder");
  // One file: frames are named by their number.
  const PoseRecording one = ReadPoseMatrices(
      dir.Write("one.txt", std::string(kIdentityRows) + kRotatedLine + "\n"));
  EXPECT_EQ(one.frame_ids, (std::vector<std::string>{"0", "1"}));
}

// ---- formats and round trips ---------------------------------------------

TEST(PoseFormatNames, ParseAndDetect) {
  EXPECT_EQ(ParsePoseFormat("auto"), PoseFormat::kAuto);
  EXPECT_EQ(ParsePoseFormat("matrices"), PoseFormat::kMatrices);
  EXPECT_EQ(ParsePoseFormat("plus"), PoseFormat::kPlus);
  EXPECT_EQ(ParsePoseFormat("csv"), PoseFormat::kCsv);
  EXPECT_THAT([] { ParsePoseFormat("mha"); },
              ThrowsMessage<InputError>(HasSubstr(
                  "unknown pose format \"mha\"; expected auto, matrices, plus "
                  "or csv")));
  TempDir dir;
  EXPECT_EQ(DetectPoseFormat(dir.path()), PoseFormat::kMatrices);
  EXPECT_EQ(DetectPoseFormat("a/rec.igs.mha"), PoseFormat::kPlus);
  EXPECT_EQ(DetectPoseFormat("rec.MHA"), PoseFormat::kPlus);
  EXPECT_EQ(DetectPoseFormat("rec.seq.nrrd"), PoseFormat::kPlus);
  EXPECT_EQ(DetectPoseFormat("ndi.CSV"), PoseFormat::kCsv);
  EXPECT_EQ(DetectPoseFormat("poses.txt"), PoseFormat::kMatrices);
  EXPECT_EQ(DetectPoseFormat("poses"), PoseFormat::kMatrices);
}

TEST(PoseFormatNames, ExplicitFormatOverridesTheExtension) {
  TempDir dir;
  const std::string path =
      dir.Write("poses.dat", "Tx,Ty,Tz,Q0,Qx,Qy,Qz\n1,2,3,1,0,0,0\n");
  PoseReadOptions options;
  options.format = PoseFormat::kCsv;
  EXPECT_EQ(ReadPoseRecording(path, options).poses.size(), 1u);
  EXPECT_THAT([&] { ReadPoseRecording(path); },
              ThrowsMessage<InputError>(HasSubstr(
                  path + ":1: expected a finite number (row 1 of matrix 1")));
}

// Post and tip tolerances (mm) after a write and read: the writers' rounding
// (half a unit of the last printed decimal per entry) times the lever arm
// of the 150 mm tip, with a margin of 10 for the solve's conditioning.
constexpr double kMatrixRoundTripMm = 10 * 150 * 0.5e-9 * 4;
constexpr double kCsvRoundTripMm = 10 * (150 * 0.5e-6 * 4 + 0.5e-4);

struct RoundTripCase {
  const char* name;
  const char* file;
  double tolerance_mm;
};

class PoseRoundTrip : public testing::TestWithParam<RoundTripCase> {};

TEST_P(PoseRoundTrip, SyntheticPivotThroughTheFormatGivesTheSameCalibration) {
  const uint64_t seed = 21;
  SCOPED_TRACE("seed " + std::to_string(seed));
  const SyntheticPivot truth = MakeSyntheticPivot(seed);
  PoseRecording written = MakePoseRecording(truth.poses);
  // Frames 3 and 7 lost: formats that can say so keep their numbering.
  written.poses.erase(written.poses.begin() + 7);
  written.frame_indices.erase(written.frame_indices.begin() + 7);
  written.poses.erase(written.poses.begin() + 3);
  written.frame_indices.erase(written.frame_indices.begin() + 3);
  written.skipped = {{3, "State Missing"}, {7, "State Missing"}};
  for (size_t k = 0; k < written.poses.size(); ++k) {
    written.tracking_error_mm.push_back(0.1 + 0.01 * k);
  }
  TempDir dir;
  const std::string path = dir.path() + "/" + GetParam().file;
  const PoseFormat format = DetectPoseFormat(path);
  if (format == PoseFormat::kMatrices) WritePoseMatrices(path, written);
  if (format == PoseFormat::kPlus) {
    WritePlusSequence(path, written, "StylusToReference");
  }
  if (format == PoseFormat::kCsv) WritePoseCsv(path, written);

  const PoseRecording read = ReadPoseRecording(path);
  ASSERT_EQ(read.poses.size(), written.poses.size());
  if (format == PoseFormat::kMatrices) {
    EXPECT_TRUE(read.skipped.empty());
  } else {
    EXPECT_EQ(read.frame_indices, written.frame_indices);
    EXPECT_EQ(DescribeSkipped(read).substr(0, 25), "2 of 15 frames skipped: 2");
  }
  if (format == PoseFormat::kCsv) {
    ASSERT_EQ(read.tracking_error_mm.size(), written.poses.size());
    for (size_t k = 0; k < read.poses.size(); ++k) {
      EXPECT_NEAR(read.tracking_error_mm[k], written.tracking_error_mm[k],
                  0.5e-4);
    }
  }
  const PivotResult result = SolvePivotAlgebraic(read.poses);
  const double tolerance = GetParam().tolerance_mm;
  EXPECT_LT((result.post - truth.post).norm(), tolerance);
  EXPECT_LT((result.tip - truth.tip).norm(), tolerance);
  EXPECT_LT(result.rms_mm, tolerance);
}

INSTANTIATE_TEST_SUITE_P(
    Formats, PoseRoundTrip,
    testing::Values(RoundTripCase{"Matrices", "poses.txt", kMatrixRoundTripMm},
                    RoundTripCase{"Plus", "poses.igs.mha", kMatrixRoundTripMm},
                    RoundTripCase{"Csv", "poses.csv", kCsvRoundTripMm}),
    [](const testing::TestParamInfo<RoundTripCase>& info) {
      return info.param.name;
    });

// The fixtures of data/poses (see data/README.md): one recording, seed 2027,
// 20 frames of which 1 and 2 were lost, in every format.
TEST(PoseFixtures, EveryFormatHoldsTheSameRecordingAndCalibration) {
  const std::string dir = CISCAL_POSE_DATA_DIR;
  const PoseRecording matrices = ReadPoseRecording(dir + "/pivot-matrices.txt");
  const PoseRecording folder = ReadPoseRecording(dir + "/pivot-matrices");
  PoseReadOptions by_name;
  by_name.transform_name = "StylusToReference";
  const PoseRecording plus = ReadPoseRecording(dir + "/pivot.igs.mha", by_name);
  const PoseRecording csv = ReadPoseRecording(dir + "/pivot.csv");
  for (const PoseRecording* rec : {&matrices, &folder, &plus, &csv}) {
    SCOPED_TRACE(rec->source);
    ASSERT_EQ(rec->poses.size(), 18u);
    for (size_t k = 0; k < rec->poses.size(); ++k) {
      // CSV rounds translations to 4 decimals, quaternions to 6.
      EXPECT_LT(MaxPoseDifference(rec->poses[k], matrices.poses[k]), 1e-4);
    }
    // The README's algebraic post, printed with 4 decimals; the truth is
    // (200, 200, 200), missed through the 0.25 mm marker noise.
    const PivotResult result = SolvePivotAlgebraic(rec->poses);
    EXPECT_LT((result.post - Vec3(200.2677, 200.1133, 199.9685)).norm(),
              kCsvRoundTripMm);
  }
  for (const PoseRecording* rec : {&plus, &csv}) {
    EXPECT_EQ(rec->frame_indices.at(0), 0);
    EXPECT_EQ(rec->frame_indices.at(1), 3);
    EXPECT_EQ(rec->skipped.size(), 2u);
  }
  ASSERT_EQ(csv.tracking_error_mm.size(), 18u);
  for (double error : csv.tracking_error_mm) {
    EXPECT_GT(error, 0.0);
    EXPECT_LT(error, 1.0);
  }
}

// Seeded mutations of every fixture (bytes replaced, inserted or deleted,
// lines dropped): a reader either reads the file or throws InputError;
// anything else (another exception, a CHECK, a crash) is a defect.
TEST(PoseFixtures, MutatedFilesFailOnlyWithInputError) {
  const std::string dir = CISCAL_POSE_DATA_DIR;
  const char kAlphabet[] = "0123456789 .-e,\n\r=_#\tNaOKStylusToRef\x01";
  TempDir temp;
  int failures = 0, reads = 0;
  for (const char* name :
       {"pivot-matrices.txt", "pivot.igs.mha", "pivot.csv"}) {
    const std::string original = ReadFileToString(dir + "/" + name);
    Rng rng(99);
    for (int trial = 0; trial < 300; ++trial) {
      std::string text = original;
      const int edits = 1 + static_cast<int>(rng() % 4);
      for (int e = 0; e < edits && !text.empty(); ++e) {
        const size_t at = rng() % text.size();
        const char c = kAlphabet[rng() % (sizeof(kAlphabet) - 1)];
        switch (rng() % 4) {
          case 0:
            text[at] = c;
            break;
          case 1:
            text.insert(at, 1, c);
            break;
          case 2:
            text.erase(at, 1 + rng() % 20);
            break;
          default:
            text.erase(at, text.find('\n', at) - at);
        }
      }
      const std::string path = temp.Write(name, text);
      try {
        ReadPoseRecording(path);
        ++reads;
      } catch (const InputError&) {
        ++failures;
      }
    }
  }
  // Both outcomes occur, so the mutations reach the checks.
  EXPECT_GT(failures, 100);
  EXPECT_GT(reads, 10);
}

// ---- timestamps (igtl_replay streams with the recording's timing)

TEST(PoseTimestamps, PlusTimestampsOfTheUsedFramesAreRead) {
  const std::string text =
      std::string(kPlusHead) +
      PlusFrame(0, "StylusToReference", kRotatedLine, "OK") +
      PlusFrame(1, "StylusToReference", kIdentityLine, "MISSING") +
      PlusFrame(2, "StylusToReference", kShiftedLine, "OK");
  const PoseRecording rec = ParsePlusSequenceHeader("rec.mha", text, "");
  EXPECT_EQ(rec.timestamps_s, (std::vector<double>{0.0, 0.2}));
  // One used frame without a Timestamp: none is timed.
  const std::string untimed =
      text + "Seq_Frame0003_StylusToReferenceTransform = " + kShiftedLine +
      "\n";
  EXPECT_TRUE(
      ParsePlusSequenceHeader("rec.mha", untimed, "").timestamps_s.empty());
  std::string malformed = text;
  const std::string time = "Seq_Frame0002_Timestamp = 0.200000";
  malformed.replace(malformed.find(time), time.size(),
                    "Seq_Frame0002_Timestamp = soon");
  EXPECT_THAT([&] { ParsePlusSequenceHeader("rec.mha", malformed, ""); },
              ThrowsMessage<InputError>(HasSubstr(
                  "rec.mha:10: expected a number (Timestamp, seconds), "
                  "found \"soon\"")));
  EXPECT_THAT(
      [&] {
        ParsePlusSequenceHeader("rec.mha",
                                text + "Seq_Frame0002_Timestamp = 0.3\n", "");
      },
      ThrowsMessage<InputError>(HasSubstr(
          "rec.mha:13: frame 2 has a second Timestamp field; expected one")));
}

TEST(PoseTimestamps, PlusWriterWritesThemBackExactly) {
  PoseRecording written = MakePoseRecording(MakeSyntheticPivot(11).poses);
  for (size_t k = 0; k < written.poses.size(); ++k) {
    written.timestamps_s.push_back(1378476416.9227552 + k / 60.0);
  }
  TempDir dir;
  const std::string path = dir.path() + "/timed.igs.mha";
  WritePlusSequence(path, written, "StylusToReference");
  EXPECT_EQ(ReadPoseRecording(path).timestamps_s, written.timestamps_s);
  written.timestamps_s.clear();
  WritePlusSequence(path, written, "StylusToReference");
  EXPECT_TRUE(ReadPoseRecording(path).timestamps_s.empty());
  EXPECT_EQ(ReadFileToString(path).find("Timestamp"), std::string::npos);
}

TEST(PoseTimestamps, NanosecondFileNamesTimeAFolder) {
  TempDir dir;
  dir.Write("1378476416922755200.txt", kIdentityRows);
  dir.Write("1378476417016760800.txt", kIdentityRows);
  const PoseRecording rec = ReadPoseRecording(dir.path());
  ASSERT_EQ(rec.timestamps_s.size(), 2u);
  EXPECT_EQ(rec.timestamps_s[0], 1378476416.0 + 0.9227552);
  // A double near 1.4e9 s resolves 2.4e-7 s.
  EXPECT_NEAR(rec.timestamps_s[1] - rec.timestamps_s[0], 0.0940056, 1e-6);
  // A name that is no such time: the folder is untimed.
  dir.Write("pose.txt", kIdentityRows);
  EXPECT_TRUE(ReadPoseRecording(dir.path()).timestamps_s.empty());
}

TEST(PoseTimestamps, TheSharedRealRecordingIsTimed) {
  const std::string real = RealPivotRecordingDir();
  if (real.empty()) GTEST_SKIP() << "no shared real recording";
  const PoseRecording rec = ReadPoseRecording(real);
  ASSERT_EQ(rec.timestamps_s.size(), rec.poses.size());
  // 1151 frames in 53.8 s, about 21 Hz.
  EXPECT_NEAR(rec.timestamps_s.back() - rec.timestamps_s.front(), 53.82, 0.01);
}

}  // namespace
}  // namespace ciscal
