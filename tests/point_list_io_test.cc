// The landmark-list readers (ciscal/core/point_list_io.h) and the JSON reader
// under them: good files of every format, round trips through the writers,
// and bad files refused naming the file and line.

#include "ciscal/core/point_list_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ciscal/core/error.h"
#include "ciscal/core/json_reader.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

using testing::HasSubstr;
using testing::StartsWith;

// The message of the InputError that reading `name` with `text` throws,
// after the file's path.
template <typename Reader>
std::string RefusalBy(const Reader& read, const std::string& name,
                      const std::string& text) {
  TempDir dir;
  const std::string path = dir.Write(name, text);
  try {
    read(path);
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_THAT(message, StartsWith(path + ":"));
    return message.substr(path.size());
  }
  ADD_FAILURE() << "accepted " << name;
  return "";
}

std::string Refusal(const std::string& name, const std::string& text) {
  return RefusalBy(ReadPointList, name, text);
}

PointList Read(const std::string& name, const std::string& text) {
  TempDir dir;
  return ReadPointList(dir.Write(name, text));
}

TEST(PointListCsv, UnlabelledWithAndWithoutHeader) {
  for (const std::string text :
       {"x,y,z\n1,2,3\n4 ,5, 6\n\n# a comment\n7,8,9\n",
        "1 2 3\n4\t5 6\n7,8,9"}) {
    const PointList list = Read("p.csv", text);
    ASSERT_EQ(list.points.size(), 3);
    EXPECT_TRUE(list.labels.empty());
    EXPECT_EQ(list.points.point(1), Vec3(4, 5, 6));
    EXPECT_EQ(list.format, PointListFormat::kCsv);
  }
}

TEST(PointListCsv, Labelled) {
  for (const std::string text :
       {"label,x,y,z\nA,1,2,3\n\"B 2\",4,5,6\n", "A,1,2,3\nB 2,4,5,6\n"}) {
    const PointList list = Read("p.csv", text);
    ASSERT_EQ(list.points.size(), 2);
    EXPECT_EQ(list.labels, (std::vector<std::string>{"A", "B 2"}));
    EXPECT_EQ(list.points.point(1), Vec3(4, 5, 6));
  }
  EXPECT_EQ(Read("p.txt", "A 1 2 3\nB 4 5 6\n").labels,
            (std::vector<std::string>{"A", "B"}));
}

TEST(PointListCsv, BadFilesNameTheLine) {
  EXPECT_THAT(Refusal("p.csv", "label,x,y,z\nA,1,2,3\nA,4,5,6\n"),
              StartsWith(":3: duplicate label \"A\" (point 1 has it too)"));
  EXPECT_THAT(Refusal("p.csv", "x,y,z\n1,2,3\n1,2,3,4\n"),
              StartsWith(":3: expected 3 numbers \"x, y, z\" (point 2 of x, "
                         "y, z), found 4 fields"));
  EXPECT_THAT(Refusal("p.csv", "A,1,2,3\nB,1,2\n"),
              StartsWith(":2: expected 3 numbers"));
  EXPECT_THAT(Refusal("p.csv", "1,2,3\n1,2,nan\n"),
              StartsWith(":2: expected a finite number"));
  EXPECT_THAT(Refusal("p.csv", "name,px,py,pz\n1,2,3\n"),
              StartsWith(":1: expected point lines"));
  EXPECT_THAT(Refusal("p.csv", "x,y,z\n\n"),
              StartsWith(":2: expected point lines"));
  EXPECT_THAT(Refusal("p.csv", ""), StartsWith(":1: expected point lines"));
}

const char kFcsv[] =
    "# Markups fiducial file version = 4.13\n"
    "# CoordinateSystem = LPS\n"
    "# columns = "
    "id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n"
    "0,-19.9,13.9,29.4,0,0,0,1,1,1,0,F-1,,\n"
    "1,-7.3,-76.9,17.5,0,0,0,1,1,1,0,F-2,,vtkMRMLScalarVolumeNode1\n"
    "2,81.7,-42.9,9.6,0,0,0,1,1,1,0,F-3,,,2,0\n";

TEST(PointListFcsv, LpsIsReturnedAsRas) {
  const PointList list = Read("f.fcsv", kFcsv);
  EXPECT_EQ(list.format, PointListFormat::kSlicerFcsv);
  ASSERT_EQ(list.points.size(), 3);
  EXPECT_EQ(list.labels, (std::vector<std::string>{"F-1", "F-2", "F-3"}));
  EXPECT_EQ(list.points.point(0), Vec3(19.9, -13.9, 29.4));
  EXPECT_THAT(list.coordinates, HasSubstr("LPS"));
  std::string ras = kFcsv;
  ras.replace(ras.find("= LPS"), 5, "= RAS");
  EXPECT_EQ(Read("f.fcsv", ras).points.point(0), Vec3(-19.9, 13.9, 29.4));
  ras.replace(ras.find("= RAS"), 5, "= 0");  // Slicer 4's RAS
  EXPECT_EQ(Read("f.fcsv", ras).points.point(0), Vec3(-19.9, 13.9, 29.4));
}

TEST(PointListFcsv, EmptyLabelsPairByOrder) {
  const PointList list =
      Read("f.fcsv",
           "# columns = "
           "id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n"
           "0,1,2,3,0,0,0,1,1,1,0,,,\n1,4,5,6,0,0,0,1,1,1,0,B,,\n");
  EXPECT_TRUE(list.labels.empty());
  EXPECT_EQ(list.notes.size(), 1u);
  EXPECT_EQ(list.points.point(0), Vec3(1, 2, 3));  // RAS without the line
}

TEST(PointListFcsv, BadFiles) {
  std::string text = kFcsv;
  EXPECT_THAT(Refusal("f.fcsv", text.substr(text.find("0,-19"))),
              StartsWith(":1: expected the header \"# columns = id,x,y,z"));
  text.replace(text.find("13.9"), 4, "13.9x");
  EXPECT_THAT(Refusal("f.fcsv", text),
              StartsWith(":4: expected a finite number in column 3 (y), "
                         "found \"13.9x\""));
  EXPECT_THAT(Refusal("f.fcsv", std::string(kFcsv) + "3,1,2\n"),
              StartsWith(":7: expected the 14 fields of \"# columns\""));
  std::string system = kFcsv;
  system.replace(system.find("= LPS"), 5, "= XYZ");
  EXPECT_THAT(Refusal("f.fcsv", system),
              StartsWith(":2: expected CoordinateSystem = LPS or RAS"));
  EXPECT_THAT(Refusal("f.fcsv", "# columns = id,x,z,y\n"),
              StartsWith(":1: expected \"# columns = id,x,y,z,...\""));
  EXPECT_THAT(Refusal("f.fcsv", "# columns = id,x,y,z\n"),
              StartsWith(":1: expected control point lines"));
}

const char kMarkups[] = R"({
  "@schema": "https://raw.githubusercontent.com/Slicer/Slicer/main/Modules/Loadable/Markups/Resources/Schema/markups-schema-v1.0.0.json#",
  "markups": [{"type": "Fiducial", "coordinateSystem": "LPS", "controlPoints": [
    { "label": "F-1", "position": [-53.5, -73.25, 0.0] },
    { "label": "F-2", "position": [49.75, -88.5, 1e1], "positionStatus": "defined" },
    { "label": "F-3", "positionStatus": "missing" },
    { "label": "F-\u00e9", "position": [-25.0, 59.0, 0.0] }
  ]}]
})";

TEST(PointListMarkupsJson, LpsIsReturnedAsRasAndMissingPointsSkipped) {
  const PointList list = Read("f.mrk.json", kMarkups);
  EXPECT_EQ(list.format, PointListFormat::kSlicerMarkupsJson);
  ASSERT_EQ(list.points.size(), 3);
  EXPECT_EQ(list.labels,
            (std::vector<std::string>{"F-1", "F-2", "F-\xC3\xA9"}));
  EXPECT_EQ(list.points.point(1), Vec3(-49.75, 88.5, 10.0));
  ASSERT_EQ(list.notes.size(), 1u);
  EXPECT_THAT(list.notes[0], HasSubstr("1 control points skipped"));
  std::string ras = kMarkups;
  ras.replace(ras.find("\"LPS\""), 5, "\"RAS\"");
  EXPECT_EQ(Read("f.mrk.json", ras).points.point(1), Vec3(49.75, -88.5, 10.0));
}

TEST(PointListMarkupsJson, BadFilesNameTheLine) {
  std::string text = kMarkups;
  std::string no_position = text;
  no_position.replace(no_position.find("\"position\": [-53.5"), 10, "\"pos\"");
  EXPECT_THAT(Refusal("f.mrk.json", no_position),
              StartsWith(":4: expected \"position\" in controlPoints[0]"));
  std::string two = text;
  two.replace(two.find("[-53.5, -73.25, 0.0]"), 20, "[-53.5, -73.25]");
  EXPECT_THAT(Refusal("f.mrk.json", two),
              StartsWith(":4: expected controlPoints[0].position as [x, y, "
                         "z], found an array of 2"));
  std::string trailing = text;
  trailing.replace(trailing.find("0.0] }\n  ]"), 6, "0.0] },");
  EXPECT_THAT(Refusal("f.mrk.json", trailing),
              StartsWith(":8: expected a JSON value, found \"]"));
  EXPECT_THAT(
      Refusal("f.mrk.json", "{\"markups\": []}"),
      StartsWith(":1: expected one markups node in \"markups\", found 0"));
  EXPECT_THAT(Refusal("f.json", "{\"points\": []}"),
              StartsWith(":1: expected \"markups\" (3D Slicer markups JSON) or "
                         "\"posts\""));
  EXPECT_THAT(Refusal("f.json", "{\"tip\": [1, 2, 3], \"post\": [4, 5, 6]}"),
              StartsWith(":1: a report of one pivot (\"post\"); expected "
                         "\"posts\""));
  EXPECT_THAT(Refusal("f.json", "{\"posts\": [[1, 2, NaN]]}"),
              StartsWith(":1: expected a JSON value, found \"NaN"));
  EXPECT_THAT(Refusal("f.json", "{\"posts\": [[1, 2, 1e999]]}"),
              StartsWith(":1: expected a finite number, found \"1e999\""));
  EXPECT_THAT(Refusal("f.json", "{\"posts\": 1, \"posts\": 2}"),
              StartsWith(":1: duplicate key \"posts\""));
  EXPECT_THAT(Refusal("f.json", "{\"posts\": [[1, 2, 3]]} x"),
              StartsWith(":1: expected the end of the JSON document"));
  EXPECT_THAT(Refusal("f.json", "\n\n{\"posts\": \"abc"),
              StartsWith(":3: unterminated string"));
  EXPECT_THAT(Refusal("f.json", std::string(100, '[')),
              StartsWith(":1: JSON nested deeper than 64 levels"));
  EXPECT_THAT(Refusal("f.json", ""), StartsWith(":1: the file is empty"));
}

TEST(PointListPostsJson, PostsInOrder) {
  const PointList list =
      Read("pivots.json",
           "{\"tip\": [0, 0, -150],\n \"posts\": [[1, 2, 3],\n "
           "[4, 5, 6.5]], \"post_sigma_mm\": [[0.1, 0.1, 0.1]]}");
  EXPECT_EQ(list.format, PointListFormat::kPostsJson);
  ASSERT_EQ(list.points.size(), 2);
  EXPECT_TRUE(list.labels.empty());
  EXPECT_EQ(list.points.point(1), Vec3(4, 5, 6.5));
}

// Every writer's text reads back as the list written, to the last bit.
TEST(PointListFormats, RoundTrip) {
  PointList list;
  Eigen::Matrix3Xd points(3, 3);
  points << 1.0 / 3, -2e-7, 123456.789, 0.1, 0.2, -0.3, 5, 6, 7;
  list.points = PointCloud(points);
  list.labels = {"a", "B-2", "c 3"};
  for (PointListFormat format :
       {PointListFormat::kCsv, PointListFormat::kSlicerFcsv,
        PointListFormat::kSlicerMarkupsJson, PointListFormat::kPostsJson}) {
    const std::string name = format == PointListFormat::kCsv ? "p.csv"
                             : format == PointListFormat::kSlicerFcsv
                                 ? "p.fcsv"
                                 : "p.mrk.json";
    const PointList back = Read(name, FormatPointList(format, list));
    EXPECT_EQ(back.format, format) << PointListFormatName(format);
    EXPECT_EQ(back.points.points(), list.points.points())
        << PointListFormatName(format);
    EXPECT_EQ(back.labels, format == PointListFormat::kPostsJson
                               ? std::vector<std::string>{}
                               : list.labels);
  }
}

TEST(PointCovariances, OneThreeOrSixNumbers) {
  TempDir dir;
  const PointCovariances c = ReadPointCovariances(
      dir.Write("c.csv", "# sigmas\n0.5\n0.1 0.2 0.3\n1, 0.1, 0, 2, 0, 3\n"));
  ASSERT_EQ(c.covariances.size(), 3u);
  EXPECT_TRUE(c.labels.empty());
  EXPECT_EQ(c.covariances[0], 0.25 * Eigen::Matrix3d::Identity());
  EXPECT_NEAR(c.covariances[1](2, 2), 0.09, 1e-15);
  EXPECT_EQ(c.covariances[2](0, 1), 0.1);
  EXPECT_EQ(c.covariances[2](1, 0), 0.1);
  EXPECT_EQ(c.covariances[2](2, 2), 3.0);
  const PointCovariances labelled =
      ReadPointCovariances(dir.Write("l.csv", "F-1,0.5\nF-2,0.1,0.2,0.3\n"));
  EXPECT_EQ(labelled.labels, (std::vector<std::string>{"F-1", "F-2"}));
}

TEST(PointCovariances, BadFiles) {
  const auto refusal = [](const std::string& text) {
    return RefusalBy(ReadPointCovariances, "c.csv", text);
  };
  EXPECT_THAT(refusal("0.5\n1,0.1\n"),
              StartsWith(":2: expected 1 (sigma), 3 (sigma_x, sigma_y, "
                         "sigma_z) or 6"));
  EXPECT_THAT(refusal("1, 2, 0, 1, 0, 1\n"),
              StartsWith(":1: expected a positive definite covariance"));
  EXPECT_THAT(refusal("0\n"),
              StartsWith(":1: expected a positive definite covariance"));
  EXPECT_THAT(refusal("A,0.5\n0.5\n"),
              StartsWith(":2: expected a label first"));
  EXPECT_THAT(refusal("0.5,abc\n"), StartsWith(":1: expected a finite number"));
  EXPECT_THAT(refusal("\n"), StartsWith(":1: expected covariance lines"));
}

}  // namespace
}  // namespace ciscal
