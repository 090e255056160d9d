#include "ciscal/core/pa1_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include "ciscal/core/error.h"
#include "ciscal/core/file_util.h"
#include "ciscal/sim/synthetic.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

using testing::HasSubstr;

// The writers print two decimals, so a round trip agrees to 0.005 mm.
constexpr double kRounding = 0.005 + 1e-9;

bool Near(const PointCloud& a, const PointCloud& b) {
  return a.size() == b.size() &&
         (a.points() - b.points()).cwiseAbs().maxCoeff() <= kRounding;
}

class Pa1IoTest : public testing::Test {
 protected:
  void SetUp() override {
    Rng rng(7);
    data_ = GeneratePa1Dataset(Pa1Scenario{}, &rng);
  }
  std::string Path(const std::string& name) const {
    return dir_.path() + "/" + name;
  }
  TempDir dir_;
  Pa1Dataset data_;
};

TEST_F(Pa1IoTest, CalBodyRoundTrip) {
  WriteCalBody(Path("s-calbody.txt"), data_.calbody);
  EXPECT_THAT(ReadFileToString(Path("s-calbody.txt")),
              testing::StartsWith("8, 8, 27, s-calbody.txt\n"));
  const CalBody body = ReadCalBody(Path("s-calbody.txt"));
  EXPECT_TRUE(Near(body.em_base_optical, data_.calbody.em_base_optical));
  EXPECT_TRUE(Near(body.object_optical, data_.calbody.object_optical));
  EXPECT_TRUE(Near(body.object_em, data_.calbody.object_em));
}

TEST_F(Pa1IoTest, CalReadingsRoundTrip) {
  WriteCalReadings(Path("s-calreadings.txt"), data_.calreadings);
  const auto frames = ReadCalReadings(Path("s-calreadings.txt"));
  ASSERT_EQ(frames.size(), data_.calreadings.size());
  for (size_t k = 0; k < frames.size(); ++k) {
    EXPECT_TRUE(
        Near(frames[k].em_base_optical, data_.calreadings[k].em_base_optical));
    EXPECT_TRUE(
        Near(frames[k].object_optical, data_.calreadings[k].object_optical));
    EXPECT_TRUE(Near(frames[k].object_em, data_.calreadings[k].object_em));
  }
}

TEST_F(Pa1IoTest, PivotFilesRoundTrip) {
  WriteEmPivot(Path("s-empivot.txt"), data_.empivot);
  WriteOptPivot(Path("s-optpivot.txt"), data_.optpivot);
  const EmPivot em = ReadEmPivot(Path("s-empivot.txt"));
  const auto opt = ReadOptPivot(Path("s-optpivot.txt"));
  ASSERT_EQ(em.frames.size(), data_.empivot.frames.size());
  ASSERT_EQ(opt.size(), data_.optpivot.size());
  for (size_t k = 0; k < em.frames.size(); ++k) {
    EXPECT_TRUE(Near(em.frames[k], data_.empivot.frames[k]));
    EXPECT_TRUE(
        Near(opt[k].em_base_optical, data_.optpivot[k].em_base_optical));
    EXPECT_TRUE(Near(opt[k].probe_optical, data_.optpivot[k].probe_optical));
  }
}

TEST_F(Pa1IoTest, Output1RoundTripAndFormat) {
  WriteOutput1(Path("s-output1.txt"), data_.truth);
  const std::string text = ReadFileToString(Path("s-output1.txt"));
  EXPECT_THAT(text, testing::StartsWith("27, 8, s-output1.txt\n"));
  // %8.2f joined by ", ".
  EXPECT_THAT(text, testing::MatchesRegex(
                        "[^\n]*\n( *-?[0-9]+\\.[0-9][0-9], ){2} *-?[0-9]+\\."
                        "[0-9][0-9]\n(.|\n)*"));
  const Output1 back = ReadOutput1(Path("s-output1.txt"));
  EXPECT_LE((back.em_post - data_.truth.em_post).cwiseAbs().maxCoeff(),
            kRounding);
  EXPECT_LE((back.opt_post - data_.truth.opt_post).cwiseAbs().maxCoeff(),
            kRounding);
  ASSERT_EQ(back.c_expected.size(), 8u);
  EXPECT_TRUE(Near(back.c_expected[3], data_.truth.c_expected[3]));
}

TEST_F(Pa1IoTest, AuxiliaryRoundTripAndCourseSyntax) {
  WriteAuxiliary(Path("s-auxilliary1.txt"), data_.auxiliary);
  const Auxiliary back = ReadAuxiliary(Path("s-auxilliary1.txt"));
  ASSERT_TRUE(back.em_post_actual && back.opt_post_actual);
  EXPECT_FALSE(back.em_post_estimated.has_value());
  EXPECT_LE((*back.em_post_actual - data_.truth.em_post).norm(), 0.01);

  const std::string course = dir_.Write(
      "c-auxilliary1.txt",
      "c-auxilliary1.txt\nEM noise =       0.00\n"
      "EM pivot post actual position =   195.30,   196.86,   200.50\n"
      "EM pivot post est    position =   194.15,   194.78,   198.09\n"
      "Optical pivot post actual position =   405.59,   404.50,   191.17\n"
      "Cal EM observed - cal EM estimated\n  0:    -1.06,    -2.00,    "
      "-1.94\n");
  const Auxiliary parsed = ReadAuxiliary(course);
  EXPECT_EQ(*parsed.em_post_actual, Vec3(195.30, 196.86, 200.50));
  EXPECT_EQ(*parsed.em_post_estimated, Vec3(194.15, 194.78, 198.09));
  EXPECT_EQ(*parsed.opt_post_actual, Vec3(405.59, 404.50, 191.17));
  EXPECT_FALSE(parsed.opt_post_estimated.has_value());
}

TEST_F(Pa1IoTest, EveryReaderNamesFileAndLine) {
  using Reader = std::function<void(const std::string&)>;
  const std::vector<std::pair<std::string, Reader>> readers = {
      {"calbody", [](const std::string& p) { ReadCalBody(p); }},
      {"calreadings", [](const std::string& p) { ReadCalReadings(p); }},
      {"empivot", [](const std::string& p) { ReadEmPivot(p); }},
      {"optpivot", [](const std::string& p) { ReadOptPivot(p); }},
      {"output1", [](const std::string& p) { ReadOutput1(p); }},
  };
  for (const auto& [name, read] : readers) {
    SCOPED_TRACE(name);
    // A header of 1s then a non-number: every kind fails on line 2.
    const std::string path =
        dir_.Write(name + ".txt", "1, 1, 1, 1, x\n1, 2, oops\n");
    try {
      read(path);
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(path + ":"));
    }
    EXPECT_THROW(read(dir_.Write(name + "-empty.txt", "")), InputError);
    EXPECT_THROW(read(Path("missing.txt")), InputError);
  }
}

TEST_F(Pa1IoTest, AtomicWriteLeavesNoFileWhenFolderIsMissing) {
  EXPECT_THROW(WriteOutput1(Path("no/such/dir/x-output1.txt"), data_.truth),
               InputError);
  EXPECT_FALSE(PathExists(Path("no")));
}

TEST_F(Pa1IoTest, WrittenFilesGetTheUsualMode) {
  // Not mkstemp's 0600: other users may read a calibration result.
  WriteOutput1(Path("m-output1.txt"), data_.truth);
  struct stat info;
  ASSERT_EQ(stat(Path("m-output1.txt").c_str(), &info), 0);
  const mode_t mask = umask(0);
  umask(mask);
  EXPECT_EQ(info.st_mode & 0777, 0666 & ~mask);
}

TEST(BaseName, LastComponent) {
  EXPECT_EQ(BaseName("a/b/pa1-debug-a"), "pa1-debug-a");
  EXPECT_EQ(BaseName("pa1-debug-a"), "pa1-debug-a");
}

}  // namespace
}  // namespace ciscal
