#include "tests/ndi_fixture.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ciscal {

std::string NdiHeaderRow(int num_tools, int width) {
  std::string row = "Tools";
  int fields = 1;
  for (int t = 0; t < num_tools; ++t) {
    row += std::string(",") + (t == 0 ? kNdiTool1 : kNdiTool2) +
           ",Frame,Face,State,Q0,Qx,Qy,Qz,Tx,Ty,Tz,Error,Markers";
    for (int k = 0; k < 4; ++k) row += ",State,Tx,Ty,Tz";
    fields += 29;
  }
  for (; fields < width; ++fields) row += ",";
  return row + "\n";
}

std::string NdiToolFields(const char* tool, int frame, bool ok, double deg,
                          const Vec3& t) {
  if (!ok) {
    std::string fields =
        std::string(tool) + "," + std::to_string(frame) + ",1,Too Few Markers";
    for (int k = 0; k < 7; ++k) fields += std::string(",") + kNdiLost;
    fields += ",0,20";
    for (int k = 0; k < 20; ++k) {
      fields += std::string(k % 3 == 0 ? ",OK" : ",Missing") + "," + kNdiLost +
                "," + kNdiLost + "," + kNdiLost;
    }
    return fields;
  }
  char buffer[256];
  const double half = deg * M_PI / 360;
  std::snprintf(buffer, sizeof(buffer),
                "%s,%d,1,OK,%.7f,0,0,%.7f,%.3f,%.3f,%.3f,0.1,4", tool, frame,
                std::cos(half), std::sin(half), t.x(), t.y(), t.z());
  std::string fields = buffer;
  const Rigid3 pose =
      MakeRigid(Eigen::AngleAxisd(deg * M_PI / 180, Vec3::UnitZ()).matrix(), t);
  for (const Vec3& m :
       {Vec3(0, 0, 0), Vec3(50, 0, 0), Vec3(0, 30, 0), Vec3(10, 10, 40)}) {
    const Vec3 p = pose * m;
    std::snprintf(buffer, sizeof(buffer), ",OK,%.3f,%.3f,%.3f", p.x(), p.y(),
                  p.z());
    fields += buffer;
  }
  return fields;
}

std::string NdiPadded(const std::string& row, int width) {
  int fields = 1;
  for (char c : row) fields += c == ',';
  return row + std::string(std::max(0, width - fields), ',') + "\n";
}

std::string NdiOneToolFile(int num_frames) {
  const int width = 60;
  std::string text = NdiHeaderRow(1, width);
  for (int frame = 1; frame <= num_frames; ++frame) {
    text += NdiPadded("1," + NdiToolFields(kNdiTool1, frame, true, 7.0 * frame),
                      width);
  }
  return text;
}

}  // namespace ciscal
