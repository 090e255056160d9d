#include "ciscal/core/point_list_io.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <sstream>

#include "ciscal/core/error.h"
#include "ciscal/core/json_reader.h"
#include "ciscal/core/json_util.h"
#include "ciscal/core/pose_io_internal.h"
#include "ciscal/core/string_util.h"
#include "ciscal/core/text_reader.h"

namespace ciscal {
namespace {

using pose_io_internal::EndsWith;
using pose_io_internal::Lower;
using pose_io_internal::SplitCsv;

constexpr char kCsvNoneFound[] =
    "expected point lines \"x, y, z\" or \"label, x, y, z\" (after an "
    "optional header line naming those columns), found none";

// Gathers the points and labels, refusing duplicate labels and too many
// points; `fail` reports at the current line of the file.
class PointCollector {
 public:
  explicit PointCollector(std::function<void(const std::string&)> fail)
      : fail_(std::move(fail)) {}

  void Add(const Vec3& point, const std::string& label) {
    if (static_cast<long long>(points_.size()) >= TextReader::kMaxCount) {
      fail_("more than " + std::to_string(TextReader::kMaxCount) +
            " points; expected a landmark list");
    }
    if (!label.empty()) {
      const auto [it, inserted] =
          first_index_.emplace(label, static_cast<int>(points_.size()));
      if (!inserted) {
        fail_("duplicate label " + QuoteForMessage(label) + " (point " +
              std::to_string(it->second + 1) +
              " has it too); expected each label once");
      }
    }
    points_.push_back(point);
    labels_.push_back(label);
  }

  // Moves the points into `list`; labelled only when every label is set.
  void Finish(PointList* list) const {
    Eigen::Matrix3Xd m(3, points_.size());
    for (size_t i = 0; i < points_.size(); ++i) m.col(i) = points_[i];
    list->points = PointCloud(std::move(m));
    const bool all_labelled =
        std::none_of(labels_.begin(), labels_.end(),
                     [](const std::string& l) { return l.empty(); });
    list->labels = all_labelled ? labels_ : std::vector<std::string>{};
    if (!all_labelled && !first_index_.empty()) {
      list->notes.push_back(
          "some points have no label: the list is paired by order");
    }
  }

  bool empty() const { return points_.empty(); }
  int size() const { return static_cast<int>(points_.size()); }

 private:
  std::function<void(const std::string&)> fail_;
  std::vector<Vec3> points_;
  std::vector<std::string> labels_;
  std::map<std::string, int> first_index_;
};

// The fields of a line as TextReader splits a point line: comma-separated
// or, without a comma, white-space separated; at most `max_fields`.
std::vector<std::string> LineFields(const std::string& line,
                                    size_t max_fields) {
  if (line.find(',') != std::string::npos) return SplitCsv(line, max_fields);
  std::istringstream stream(line);
  std::vector<std::string> fields;
  std::string field;
  while (fields.size() < max_fields && stream >> field) fields.push_back(field);
  return fields;
}

bool IsCommentOrBlank(const std::string& line) {
  const size_t first = line.find_first_not_of(" \t\r");
  return first == std::string::npos || line[first] == '#';
}

PointList ReadCsv(const std::string& path) {
  TextReader reader(path);
  PointList list;
  list.source = path;
  list.format = PointListFormat::kCsv;
  list.coordinates = "as in the file";
  PointCollector points([&reader](const std::string& m) { reader.Fail(m); });
  int layout = 0;  // 3 or 4 fields, once known
  std::string line;
  while (reader.NextLine(&line)) {
    if (IsCommentOrBlank(line)) continue;
    if (layout == 0) {
      std::vector<std::string> names = SplitCsv(Lower(line), 5);
      if (names == std::vector<std::string>{"x", "y", "z"} ||
          names == std::vector<std::string>{"label", "x", "y", "z"}) {
        layout = static_cast<int>(names.size());
        continue;
      }
      if (line.find_first_of("0123456789") == std::string::npos) {
        reader.Fail(std::string(kCsvNoneFound) + "; the first line is " +
                    QuoteForMessage(line, 20));
      }
      layout = LineFields(line, 5).size() == 4 ? 4 : 3;
    }
    const std::string what = "point " + std::to_string(points.size() + 1) +
                             " of " +
                             (layout == 4 ? "label, x, y, z" : "x, y, z");
    std::string label, rest = line;
    if (layout == 4) {
      const size_t begin = line.find_first_not_of(" \t");
      const size_t comma = line.find(',');
      const size_t end =
          comma != std::string::npos ? comma : line.find_first_of(" \t", begin);
      label = SplitCsv(line.substr(0, end)).at(0);
      rest = end == std::string::npos ? "" : line.substr(end + 1);
      if (label.empty()) reader.Fail("expected a label before x, y, z");
    }
    points.Add(reader.ParsePoint(rest, what), label);
  }
  if (points.empty()) reader.Fail(kCsvNoneFound);
  points.Finish(&list);
  if (layout == 4) CHECK_EQ(list.labels.size(), list.points.size());
  return list;
}

// The conversion of a Slicer file's coordinates to RAS.
Vec3 ToRas(const Vec3& p, bool lps) {
  return lps ? Vec3(-p.x(), -p.y(), p.z()) : p;
}

std::string SlicerCoordinates(bool lps) {
  return lps ? "RAS (the file's LPS with x and y negated)"
             : "RAS (as in the file)";
}

PointList ReadFcsv(const std::string& path) {
  TextReader reader(path);
  PointList list;
  list.source = path;
  list.format = PointListFormat::kSlicerFcsv;
  PointCollector points([&reader](const std::string& m) { reader.Fail(m); });
  std::vector<std::string> columns;
  int x = -1, label = -1;
  bool lps = false;
  std::string line;
  while (reader.NextLine(&line)) {
    const size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    if (line[first] == '#') {
      const size_t equals = line.find('=');
      if (equals == std::string::npos) continue;
      const std::string key = Lower(
          SplitAndTrim(line.substr(first + 1, equals - first - 1), ',').at(0));
      const std::string value =
          SplitAndTrim(line.substr(equals + 1), '\n').at(0);
      if (key == "coordinatesystem") {
        const std::string v = Lower(value);
        if (v != "lps" && v != "ras" && v != "0" && v != "1") {
          reader.Fail(
              "expected CoordinateSystem = LPS or RAS (or 1, 0), found " +
              QuoteForMessage(value));
        }
        lps = v == "lps" || v == "1";
      } else if (key == "columns") {
        columns = SplitCsv(Lower(value), 1000);
        const auto index = [&columns](const std::string& name) {
          const auto it = std::find(columns.begin(), columns.end(), name);
          return it == columns.end() ? -1
                                     : static_cast<int>(it - columns.begin());
        };
        x = index("x");
        label = index("label");
        if (x < 0 || index("y") != x + 1 || index("z") != x + 2) {
          reader.Fail(
              "expected \"# columns = id,x,y,z,...\" with x, y, z side by "
              "side, found " +
              QuoteForMessage(value));
        }
      }
      continue;
    }
    if (columns.empty()) {
      reader.Fail(
          "expected the header \"# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,"
          "lock,label,desc,associatedNodeID\" before the first point (3D "
          "Slicer .fcsv), found " +
          QuoteForMessage(line));
    }
    const std::vector<std::string> fields = SplitCsv(line, columns.size() + 3);
    if (fields.size() < columns.size() || fields.size() > columns.size() + 2) {
      reader.Fail("expected the " + std::to_string(columns.size()) +
                  " fields of \"# columns\" (or 2 more, as Slicer 5 writes), "
                  "found " +
                  (fields.size() > columns.size() + 2
                       ? std::string("more")
                       : std::to_string(fields.size())));
    }
    Vec3 p;
    for (int k = 0; k < 3; ++k) {
      const std::string& field = fields[x + k];
      if (!ParseFiniteDouble(field, &p[k])) {
        reader.Fail("expected a finite number in column " +
                    std::to_string(x + k + 1) + " (" + "xyz"[k] + "), found " +
                    QuoteForMessage(field, 40));
      }
      if (std::fabs(p[k]) > TextReader::kMaxAbsCoordinate) {
        reader.Fail("expected a coordinate within +-1e9 mm in column " +
                    std::to_string(x + k + 1) + ", found " +
                    QuoteForMessage(field, 40));
      }
    }
    points.Add(p, label >= 0 ? fields[label] : std::string());
  }
  if (points.empty()) {
    reader.Fail(
        "expected control point lines after the \"# columns\" header (3D "
        "Slicer .fcsv), found none");
  }
  points.Finish(&list);
  // Converted after reading: the CoordinateSystem line may come anywhere in
  // the header.
  Eigen::Matrix3Xd ras = list.points.points();
  for (int i = 0; i < ras.cols(); ++i) ras.col(i) = ToRas(ras.col(i), lps);
  list.points = PointCloud(std::move(ras));
  list.coordinates = SlicerCoordinates(lps);
  return list;
}

// Fails at `value`'s line.
[[noreturn]] void FailAt(const std::string& path, const JsonValue& value,
                         const std::string& message) {
  throw InputError(PathForMessage(path) + ":" + std::to_string(value.line) +
                   ": " + message);
}

const JsonValue& Member(const std::string& path, const JsonValue& object,
                        const std::string& key, JsonValue::Type type,
                        const std::string& expected) {
  const JsonValue* member = object.Find(key);
  if (member == nullptr) {
    FailAt(path, object, "expected \"" + key + "\" (" + expected + ")");
  }
  if (member->type != type) {
    FailAt(path, *member,
           "expected \"" + key + "\" to be " + JsonTypeName(type) + " (" +
               expected + "), found " + JsonTypeName(member->type));
  }
  return *member;
}

Vec3 JsonPoint(const std::string& path, const JsonValue& value,
               const std::string& what) {
  if (value.type != JsonValue::Type::kArray || value.items.size() != 3) {
    FailAt(path, value,
           "expected " + what + " as [x, y, z], found " +
               (value.type == JsonValue::Type::kArray
                    ? "an array of " + std::to_string(value.items.size())
                    : std::string(JsonTypeName(value.type))));
  }
  Vec3 p;
  for (int k = 0; k < 3; ++k) {
    const JsonValue& c = value.items[k];
    if (c.type != JsonValue::Type::kNumber) {
      FailAt(
          path, c,
          "expected a number in " + what + ", found " + JsonTypeName(c.type));
    }
    if (std::fabs(c.number) > TextReader::kMaxAbsCoordinate) {
      FailAt(path, c, "expected a coordinate within +-1e9 mm in " + what);
    }
    p[k] = c.number;
  }
  return p;
}

PointList ReadMarkupsJson(const std::string& path, const JsonValue& root) {
  PointList list;
  list.source = path;
  list.format = PointListFormat::kSlicerMarkupsJson;
  const JsonValue& markups = Member(
      path, root, "markups", JsonValue::Type::kArray, "3D Slicer markups JSON");
  if (markups.items.size() != 1) {
    FailAt(path, markups,
           "expected one markups node in \"markups\", found " +
               std::to_string(markups.items.size()) +
               "; save one point list per file");
  }
  const JsonValue& node = markups.items[0];
  if (node.type != JsonValue::Type::kObject) {
    FailAt(path, node, "expected a markups node object");
  }
  bool lps = true;  // the schema's default
  if (const JsonValue* system = node.Find("coordinateSystem")) {
    if (system->type != JsonValue::Type::kString ||
        (system->string != "LPS" && system->string != "RAS")) {
      FailAt(path, *system,
             "expected \"coordinateSystem\": \"LPS\" or \"RAS\"");
    }
    lps = system->string == "LPS";
  }
  const JsonValue& control =
      Member(path, node, "controlPoints", JsonValue::Type::kArray,
             "the markups node's points");
  const JsonValue* current = &control;
  PointCollector points(
      [&path, &current](const std::string& m) { FailAt(path, *current, m); });
  int skipped = 0;
  for (size_t i = 0; i < control.items.size(); ++i) {
    const JsonValue& point = control.items[i];
    current = &point;
    const std::string what = "controlPoints[" + std::to_string(i) + "]";
    if (point.type != JsonValue::Type::kObject) {
      FailAt(path, point, "expected " + what + " to be an object");
    }
    if (const JsonValue* status = point.Find("positionStatus")) {
      if (status->type == JsonValue::Type::kString &&
          status->string != "defined") {
        ++skipped;
        continue;
      }
    }
    const JsonValue* position = point.Find("position");
    if (position == nullptr) {
      FailAt(path, point, "expected \"position\" in " + what);
    }
    std::string label;
    if (const JsonValue* l = point.Find("label")) {
      if (l->type != JsonValue::Type::kString) {
        FailAt(path, *l, "expected \"label\" of " + what + " to be a string");
      }
      label = l->string;
    }
    points.Add(ToRas(JsonPoint(path, *position, what + ".position"), lps),
               label);
  }
  if (points.empty()) {
    FailAt(path, control,
           "expected control points with a position in \"controlPoints\", "
           "found none");
  }
  points.Finish(&list);
  list.coordinates = SlicerCoordinates(lps);
  if (skipped > 0) {
    list.notes.push_back(std::to_string(skipped) +
                         " control points skipped (positionStatus not "
                         "\"defined\")");
  }
  return list;
}

PointList ReadPostsJson(const std::string& path, const JsonValue& root) {
  PointList list;
  list.source = path;
  list.format = PointListFormat::kPostsJson;
  list.coordinates = "as in the file";
  const JsonValue& posts = Member(path, root, "posts", JsonValue::Type::kArray,
                                  "the digitized posts, [[x, y, z], ...]");
  PointCollector points(
      [&path, &posts](const std::string& m) { FailAt(path, posts, m); });
  for (size_t i = 0; i < posts.items.size(); ++i) {
    points.Add(
        JsonPoint(path, posts.items[i], "posts[" + std::to_string(i) + "]"),
        "");
  }
  if (points.empty()) FailAt(path, posts, "expected posts, found none");
  points.Finish(&list);
  return list;
}

}  // namespace

const char* PointListFormatName(PointListFormat format) {
  switch (format) {
    case PointListFormat::kCsv:
      return "csv";
    case PointListFormat::kSlicerFcsv:
      return "slicer-fcsv";
    case PointListFormat::kSlicerMarkupsJson:
      return "slicer-markups-json";
    case PointListFormat::kPostsJson:
      return "posts-json";
  }
  LOG(FATAL) << "unknown PointListFormat " << static_cast<int>(format);
}

PointList ReadPointList(const std::string& path) {
  const std::string name = Lower(path);
  if (EndsWith(name, ".fcsv")) return ReadFcsv(path);
  if (!EndsWith(name, ".json")) return ReadCsv(path);
  const JsonValue root = ReadJsonFile(path);
  if (root.type != JsonValue::Type::kObject) {
    FailAt(path, root,
           "expected a JSON object with \"markups\" (3D Slicer) "
           "or \"posts\" (digitized posts)");
  }
  if (root.Find("markups") != nullptr) return ReadMarkupsJson(path, root);
  if (root.Find("posts") != nullptr) return ReadPostsJson(path, root);
  if (root.Find("post") != nullptr) {
    FailAt(path, root,
           "a report of one pivot (\"post\"); expected \"posts\", the "
           "landmarks of a multi-pivot digitization, or \"markups\" (3D "
           "Slicer markups JSON)");
  }
  FailAt(path, root,
         "expected \"markups\" (3D Slicer markups JSON) or \"posts\" "
         "(digitized posts) in the JSON object, found neither");
}

PointCovariances ReadPointCovariances(const std::string& path) {
  TextReader reader(path);
  PointCovariances result;
  result.source = path;
  std::string line;
  bool labelled = false;
  while (reader.NextLine(&line)) {
    if (IsCommentOrBlank(line)) continue;
    std::vector<std::string> fields = LineFields(line, 9);
    double value = 0.0;
    const bool has_label =
        !fields.empty() && !ParseFiniteDouble(fields[0], &value);
    if (result.covariances.empty()) labelled = has_label;
    if (has_label != labelled) {
      reader.Fail(labelled ? "expected a label first, as on the first line"
                           : "expected numbers only, as on the first line");
    }
    if (labelled) {
      result.labels.push_back(fields[0]);
      fields.erase(fields.begin());
    }
    std::vector<double> v;
    for (const std::string& field : fields) {
      if (!ParseFiniteDouble(field, &value)) {
        reader.Fail("expected a finite number, found " +
                    QuoteForMessage(field, 40));
      }
      v.push_back(value);
    }
    Eigen::Matrix3d c;
    if (v.size() == 1) {
      c = v[0] * v[0] * Eigen::Matrix3d::Identity();
    } else if (v.size() == 3) {
      c = Eigen::Vector3d(v[0] * v[0], v[1] * v[1], v[2] * v[2]).asDiagonal();
    } else if (v.size() == 6) {
      c << v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5];
    } else {
      reader.Fail(
          "expected 1 (sigma), 3 (sigma_x, sigma_y, sigma_z) or 6 (xx, xy, "
          "xz, yy, yz, zz) numbers after the optional label, found " +
          std::to_string(v.size()));
    }
    const Eigen::LLT<Eigen::Matrix3d> llt(c);
    if (llt.info() != Eigen::Success || c.maxCoeff() > 1e12 ||
        c.diagonal().minCoeff() <= 0.0) {
      reader.Fail("expected a positive definite covariance (mm^2), found " +
                  QuoteForMessage(line));
    }
    if (result.covariances.size() >=
        static_cast<size_t>(TextReader::kMaxCount)) {
      reader.Fail("too many lines; expected one per point");
    }
    result.covariances.push_back(c);
  }
  if (result.covariances.empty()) {
    reader.Fail(
        "expected covariance lines ([label,] sigma | sx, sy, sz | xx, xy, "
        "xz, yy, yz, zz), found none");
  }
  return result;
}

std::string FormatPointList(PointListFormat format, const PointList& list) {
  const bool labelled = !list.labels.empty();
  const auto label = [&list, labelled](int i) {
    return labelled ? list.labels[i] : std::string();
  };
  const auto xyz = [](const Vec3& p) {
    return StringPrintf("%.17g,%.17g,%.17g", p.x(), p.y(), p.z());
  };
  const bool lps = format == PointListFormat::kSlicerFcsv ||
                   format == PointListFormat::kSlicerMarkupsJson;
  std::string text;
  switch (format) {
    case PointListFormat::kCsv:
      text = labelled ? "label,x,y,z\n" : "x,y,z\n";
      for (int i = 0; i < list.points.size(); ++i) {
        text +=
            (labelled ? label(i) + "," : "") + xyz(list.points.point(i)) + "\n";
      }
      return text;
    case PointListFormat::kSlicerFcsv:
      text =
          "# Markups fiducial file version = 4.13\n# CoordinateSystem = "
          "LPS\n# columns = "
          "id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n";
      for (int i = 0; i < list.points.size(); ++i) {
        text += std::to_string(i) + "," +
                xyz(ToRas(list.points.point(i), lps)) + ",0,0,0,1,1,1,0," +
                label(i) + ",,\n";
      }
      return text;
    case PointListFormat::kSlicerMarkupsJson:
      text =
          "{\"@schema\": \"https://raw.githubusercontent.com/Slicer/Slicer/"
          "main/Modules/Loadable/Markups/Resources/Schema/"
          "markups-schema-v1.0.3.json#\",\n\"markups\": [{\"type\": "
          "\"Fiducial\", \"coordinateSystem\": \"LPS\", \"controlPoints\": "
          "[";
      for (int i = 0; i < list.points.size(); ++i) {
        text += std::string(i == 0 ? "" : ",") +
                "\n    {\"label\": " + JsonString(label(i)) +
                ", \"position\": [" + xyz(ToRas(list.points.point(i), lps)) +
                "]}";
      }
      return text + "\n]}]}\n";
    case PointListFormat::kPostsJson:
      text = "{\"posts\": [";
      for (int i = 0; i < list.points.size(); ++i) {
        text += std::string(i == 0 ? "" : ",") + "\n  [" +
                xyz(list.points.point(i)) + "]";
      }
      return text + "\n]}\n";
  }
  LOG(FATAL) << "unknown PointListFormat " << static_cast<int>(format);
}

}  // namespace ciscal
