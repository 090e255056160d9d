#include "ciscal/core/pose_io_internal.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "ciscal/core/string_util.h"
#include "ciscal/core/text_reader.h"

namespace ciscal {
namespace pose_io_internal {
namespace {

std::string Unquote(const std::string& field) {
  if (field.size() >= 2 && field.front() == '"' && field.back() == '"') {
    return field.substr(1, field.size() - 2);
  }
  return field;
}

}  // namespace

std::string Lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(c));
  return text;
}

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::vector<std::string> SplitCsv(const std::string& line, size_t max_fields) {
  std::vector<std::string> fields = SplitAndTrim(line, ',', max_fields);
  for (std::string& field : fields) field = Unquote(field);
  return fields;
}

std::string ToRigid(const Eigen::Matrix4d& m, Rigid3* pose) {
  const Eigen::RowVector4d last_row(0, 0, 0, 1);
  const double row_error = (m.row(3) - last_row).cwiseAbs().maxCoeff();
  if (row_error > kRigidTolerance) {
    std::ostringstream row;
    row << m.row(3);
    return "not a rigid transform: the last row is " +
           QuoteForMessage(row.str()) + ", expected 0 0 0 1";
  }
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  const double orthonormal_error =
      (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orthonormal_error > kRigidTolerance) {
    return "not a rigid transform: the rotation part is not orthonormal "
           "(|R^T R - I| reaches " +
           StringPrintf("%.3g", orthonormal_error) + ", tolerance " +
           StringPrintf("%g", kRigidTolerance) + "; scaled or sheared?)";
  }
  if (r.determinant() < 0.0) {
    return "not a rigid transform: the rotation part has determinant " +
           StringPrintf("%.3g", r.determinant()) +
           " (a reflection), expected +1";
  }
  const Vec3 t = m.topRightCorner<3, 1>();
  if (t.cwiseAbs().maxCoeff() > TextReader::kMaxAbsCoordinate) {
    return "expected a translation within +-1e9 mm, found " +
           StringPrintf("%.3g", t.cwiseAbs().maxCoeff());
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(
      r, Eigen::ComputeFullU | Eigen::ComputeFullV);
  *pose = MakeRigid(svd.matrixU() * svd.matrixV().transpose(), t);
  return "";
}

std::string PoseFromQuaternion(double q0, double qx, double qy, double qz,
                               const Vec3& translation, Rigid3* pose) {
  const Eigen::Quaterniond q(q0, qx, qy, qz);
  if (std::fabs(q.norm() - 1.0) > kRigidTolerance) {
    return "not a rigid rotation: the quaternion (Q0, Qx, Qy, Qz) has norm " +
           StringPrintf("%.6g", q.norm()) + ", expected 1 (within " +
           StringPrintf("%g", kRigidTolerance) + ")";
  }
  if (translation.cwiseAbs().maxCoeff() > TextReader::kMaxAbsCoordinate) {
    return "expected a translation within +-1e9 mm, found " +
           StringPrintf("%.3g", translation.cwiseAbs().maxCoeff());
  }
  *pose = MakeRigid(q.normalized().toRotationMatrix(), translation);
  return "";
}

bool IsIdentityPlaceholder(const Eigen::Matrix4d& m) {
  return m == Eigen::Matrix4d::Identity();
}

void AddPose(const Rigid3& pose, int frame_index, const std::string& frame_id,
             PoseRecording* recording) {
  recording->poses.push_back(pose);
  recording->frame_indices.push_back(frame_index);
  recording->frame_ids.push_back(frame_id);
}

}  // namespace pose_io_internal
}  // namespace ciscal
