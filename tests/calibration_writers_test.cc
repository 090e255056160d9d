#include "ciscal/core/calibration_writers.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "ciscal/core/error.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

using testing::HasSubstr;
using testing::ThrowsMessage;

TipCalibration SampleCalibration() {
  TipCalibration c;
  c.tip_mm = Vec3(-12.3456789012, 3.0000004, -171.123456789);
  c.error_mm = 0.4321;
  c.date = "121226_045959";
  c.source = "rec.csv (tool \"Port 2\")";
  return c;
}

// A calibrated tip rotation, to check the conventions on a full transform.
TipCalibration RotatedCalibration() {
  TipCalibration c = SampleCalibration();
  c.rotation = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).matrix();
  c.rotation_calibrated = true;
  return c;
}

std::vector<double> NumbersIn(const std::string& text) {
  std::istringstream stream(text);
  std::vector<double> values;
  double value;
  while (stream >> value) values.push_back(value);
  return values;
}

// ---- independent readers of each format, as the tools read them ---------

// PLUS reads the element's attributes; Matrix is 16 numbers row-major.
Eigen::Matrix4d ReadPlusElement(const std::string& xml, std::string* from,
                                std::string* to, double* error) {
  const size_t element = xml.find("<Transform ");
  EXPECT_NE(element, std::string::npos);
  const auto attribute = [&](const std::string& name) {
    const size_t at = xml.find(" " + name + "=\"", element);
    EXPECT_NE(at, std::string::npos) << name;
    const size_t begin = at + name.size() + 3;
    return xml.substr(begin, xml.find('"', begin) - begin);
  };
  *from = attribute("From");
  *to = attribute("To");
  *error = std::stod(attribute("Error"));
  const std::vector<double> m = NumbersIn(attribute("Matrix"));
  EXPECT_EQ(m.size(), 16u);
  Eigen::Matrix4d matrix;
  for (int i = 0; i < 16; ++i) matrix(i / 4, i % 4) = m.at(i);
  EXPECT_EQ(xml.find("/>", element) != std::string::npos, true);
  return matrix;
}

// ITK's text transform file: the header, "Transform:", then Parameters (the
// matrix A row-major, then the translation t) and FixedParameters (the
// centre c): x -> A (x - c) + c + t, in LPS, from parent. 3D Slicer shows
// the to-parent RAS transform C M^-1 C.
Eigen::Matrix4d ReadItkAsSlicerDoes(const std::string& text) {
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "#Insight Transform File V1.0");
  std::string type;
  std::vector<double> parameters, fixed;
  bool transform_0 = false;
  while (std::getline(lines, line)) {
    if (line == "#Transform 0") transform_0 = true;
    if (line.rfind("Transform: ", 0) == 0) type = line.substr(11);
    if (line.rfind("Parameters: ", 0) == 0) {
      parameters = NumbersIn(line.substr(12));
    }
    if (line.rfind("FixedParameters: ", 0) == 0) {
      fixed = NumbersIn(line.substr(17));
    }
  }
  EXPECT_TRUE(transform_0);
  EXPECT_EQ(type, "AffineTransform_double_3_3");
  EXPECT_EQ(parameters.size(), 12u);
  EXPECT_EQ(fixed.size(), 3u);
  Eigen::Matrix3d a;
  for (int i = 0; i < 9; ++i) a(i / 3, i % 3) = parameters.at(i);
  const Vec3 t(parameters.at(9), parameters.at(10), parameters.at(11));
  const Vec3 centre(fixed.at(0), fixed.at(1), fixed.at(2));
  Eigen::Matrix4d from_parent_lps = Eigen::Matrix4d::Identity();
  from_parent_lps.topLeftCorner<3, 3>() = a;
  from_parent_lps.topRightCorner<3, 1>() = t + centre - a * centre;
  const Eigen::Matrix4d c = Eigen::Vector4d(-1, -1, 1, 1).asDiagonal();
  return c * from_parent_lps.inverse() * c;
}

// numpy.loadtxt: '#' starts a comment; 4 rows of 4 numbers.
Eigen::Matrix4d ReadMatrixAsNumpyDoes(const std::string& text) {
  std::istringstream lines(text);
  std::string line;
  std::vector<double> values;
  int rows = 0;
  while (std::getline(lines, line)) {
    const std::vector<double> row = NumbersIn(line.substr(0, line.find('#')));
    if (row.empty()) continue;
    EXPECT_EQ(row.size(), 4u);
    values.insert(values.end(), row.begin(), row.end());
    ++rows;
  }
  EXPECT_EQ(rows, 4);
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i) m(i / 4, i % 4) = values.at(i);
  return m;
}

class CalibrationFormats : public testing::TestWithParam<bool> {};

TEST_P(CalibrationFormats, EachFormatReadBackGivesTheTipTo1e6Mm) {
  const TipCalibration c =
      GetParam() ? RotatedCalibration() : SampleCalibration();
  const Eigen::Matrix4d expected = TipToTool(c).matrix();
  std::string from, to;
  double error = 0;
  const Eigen::Matrix4d plus = ReadPlusElement(
      FormatCalibration(CalibrationFormat::kPlusXml, c), &from, &to, &error);
  EXPECT_EQ(from, "StylusTip");
  EXPECT_EQ(to, "Stylus");
  EXPECT_NEAR(error, 0.4321, 1e-12);
  const Eigen::Matrix4d itk =
      ReadItkAsSlicerDoes(FormatCalibration(CalibrationFormat::kItkTfm, c));
  const Eigen::Matrix4d matrix =
      ReadMatrixAsNumpyDoes(FormatCalibration(CalibrationFormat::kMatrix, c));
  for (const Eigen::Matrix4d* m : {&plus, &itk, &matrix}) {
    EXPECT_LT((m->topRightCorner<3, 1>() - c.tip_mm).norm(), 1e-6);
    EXPECT_LT((*m - expected).cwiseAbs().maxCoeff(), 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(Rotation, CalibrationFormats, testing::Bool(),
                         [](const testing::TestParamInfo<bool>& info) {
                           return info.param ? "Calibrated" : "Identity";
                         });

TEST(CalibrationWriters, EveryFileSaysWhetherTheRotationWasCalibrated) {
  for (CalibrationFormat format :
       {CalibrationFormat::kPlusXml, CalibrationFormat::kItkTfm,
        CalibrationFormat::kMatrix}) {
    SCOPED_TRACE(CalibrationFormatName(format));
    EXPECT_THAT(FormatCalibration(format, SampleCalibration()),
                HasSubstr("rotation: identity (pivot calibration gives the "
                          "tip position only"));
    EXPECT_THAT(FormatCalibration(format, RotatedCalibration()),
                HasSubstr("rotation: calibrated"));
  }
  TipCalibration c = SampleCalibration();
  c.from_frame = "NeedleTip";
  c.to_frame = "Needle";
  c.source = "a--b <c> & \"d\"\n";
  const std::string xml = FormatCalibration(CalibrationFormat::kPlusXml, c);
  EXPECT_THAT(xml, HasSubstr("<Transform From=\"NeedleTip\" To=\"Needle\""));
  EXPECT_THAT(xml, HasSubstr("Date=\"121226_045959\""));
  EXPECT_THAT(xml, HasSubstr("of a- -b &lt;c&gt; &amp; &quot;d&quot;?;"));
  c.to_frame = "needle tool";
  EXPECT_THAT([&] { FormatCalibration(CalibrationFormat::kPlusXml, c); },
              ThrowsMessage<InputError>(HasSubstr(
                  "frame name \"needle tool\": expected a PLUS coordinate "
                  "frame name")));
  EXPECT_EQ(CurrentPlusDate().size(), 13u);
}

TEST(CalibrationWriters, FormatFromTheNameOrGiven) {
  EXPECT_EQ(CalibrationFormatFromPath("a/tip.xml"),
            CalibrationFormat::kPlusXml);
  EXPECT_EQ(CalibrationFormatFromPath("tip.TFM"), CalibrationFormat::kItkTfm);
  EXPECT_EQ(CalibrationFormatFromPath("tip.txt"), CalibrationFormat::kMatrix);
  EXPECT_EQ(CalibrationFormatFromPath("tip.4x4"), CalibrationFormat::kMatrix);
  EXPECT_EQ(CalibrationFormatFromPath("tip.json"), CalibrationFormat::kJson);
  EXPECT_THAT([] { CalibrationFormatFromPath("tip.h5"); },
              ThrowsMessage<InputError>(
                  HasSubstr("tip.h5: cannot tell the output format")));
  EXPECT_EQ(ParseCalibrationFormat("itk-tfm"), CalibrationFormat::kItkTfm);
  EXPECT_THAT([] { ParseCalibrationFormat("slicer"); },
              ThrowsMessage<InputError>(HasSubstr(
                  "unknown output format \"slicer\"; expected plus-xml, "
                  "itk-tfm, matrix or json")));
}

TEST(CalibrationWriters, RefusesToOverwriteAnInputAndWritesWhole) {
  TempDir dir;
  const std::string input = dir.Write("rec.csv", "the recording\n");
  std::filesystem::create_symlink(input, dir.path() + "/link.txt");
  for (const std::string& target :
       {input, dir.path() + "/link.txt", dir.path() + "/./rec.csv"}) {
    EXPECT_THAT([&] { WriteCalibrationOutput(target, "x", {input}); },
                ThrowsMessage<InputError>(
                    HasSubstr(target + ": is an input of this run")));
  }
  EXPECT_EQ(ReadFileToString(input), "the recording\n");
  const std::string out = dir.path() + "/tip.tfm";
  const std::string text =
      FormatCalibration(CalibrationFormat::kItkTfm, SampleCalibration());
  WriteCalibrationOutput(out, text, {input});
  EXPECT_EQ(ReadFileToString(out), text);
  // A folder that does not exist: an InputError, nothing written.
  EXPECT_THROW(
      WriteCalibrationOutput(dir.path() + "/no/tip.tfm", text, {input}),
      InputError);
}

}  // namespace
}  // namespace ciscal
