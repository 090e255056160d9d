#include "ciscal/core/pa2_io.h"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "ciscal/core/course_io.h"
#include "ciscal/core/error.h"
#include "ciscal/core/text_reader.h"

namespace ciscal {
namespace {

// Rotation columns are printed with 12 decimals: orthonormal to 1e-3 is
// far looser than that rounding and far tighter than any wrong matrix.
constexpr double kRotationTolerance = 1e-3;

// One "Estimated Registration" or "RegistrationError" block being read.
struct RegistrationBlock {
  std::optional<Rigid3>* slot = nullptr;
  long long header_line = 0;
  Vec3 parts[4];  // P, R*x, R*y, R*z
  bool have[4] = {false, false, false, false};
};

// The nav label after "k " and before ':', or -1.
int NavField(const std::string& label) {
  if (label == "WRT world") return 0;
  if (label == "WRT CT") return 1;
  if (label == "Est WRT CT") return 2;
  if (label == "Est WRT world (a)" || label == "Est WRT world (b)") return 3;
  return -1;
}

// `text`'s words joined by single spaces (tabs or runs of spaces between
// them read alike).
std::string Words(const std::string& text) {
  std::istringstream stream(text);
  std::string word, words;
  while (stream >> word) words += (words.empty() ? "" : " ") + word;
  return words;
}

int RegistrationPart(const std::string& label) {
  if (label == "P") return 0;
  if (label == "R*x") return 1;
  if (label == "R*y") return 2;
  if (label == "R*z") return 3;
  return -1;
}

class Auxiliary2Parser {
 public:
  explicit Auxiliary2Parser(const std::string& path) : reader_(path) {}

  Auxiliary2 Parse() {
    std::string line;
    while (reader_.NextLine(&line)) {
      ++line_count_;
      ParseLine(line);
    }
    FinishBlock();
    if (aux_.nav.empty()) {
      reader_.Fail(
          "expected lines \"k WRT world: x, y, z\" and \"k WRT CT: x, y, z\" "
          "for navigation frames k = 0, 1, ..., found none");
    }
    for (size_t k = 0; k < aux_.nav.size(); ++k) {
      if (!seen_[k][0] || !seen_[k][1]) {
        reader_.Fail("navigation frame " + std::to_string(k) + " has no \"" +
                     std::to_string(k) +
                     (seen_[k][0] ? " WRT CT" : " WRT world") +
                     ": x, y, z\" line; every frame needs both");
      }
    }
    return aux_;
  }

 private:
  void ParseLine(const std::string& raw) {
    const std::string line = Words(raw);
    if (line == "Estimated Registration") {
      StartBlock(&aux_.course_ct_to_em);
      return;
    }
    if (line.rfind("RegistrationError", 0) == 0) {
      StartBlock(&aux_.course_registration_error);
      return;
    }
    const size_t equals = line.find('=');
    if (equals != std::string::npos) {
      const int part = RegistrationPart(Words(line.substr(0, equals)));
      if (part < 0) return;
      if (block_.slot == nullptr) {
        reader_.Fail(
            "a registration line (P, R*x, R*y, R*z) outside an \"Estimated "
            "Registration\" or \"RegistrationError\" block");
      }
      block_.parts[part] =
          reader_.ParsePoint(line.substr(equals + 1), "registration");
      block_.have[part] = true;
      return;
    }
    const size_t colon = line.find(':');
    if (colon == std::string::npos) return;
    std::istringstream words(line.substr(0, colon));
    std::string index_word;
    words >> index_word;
    std::string label;
    std::getline(words, label);
    const int field = NavField(Words(label));
    char* end = nullptr;
    const long index = std::strtol(index_word.c_str(), &end, 10);
    if (field < 0 || index_word.empty() || *end != '\0') return;
    const Vec3 point = reader_.ParsePoint(line.substr(colon + 1), "nav point");
    if (index < 0 || index > static_cast<long>(aux_.nav.size())) {
      reader_.Fail("navigation frame " + index_word +
                   " out of order; expected 0.." +
                   std::to_string(aux_.nav.size()));
    }
    if (index == static_cast<long>(aux_.nav.size())) {
      aux_.nav.emplace_back();
      seen_.push_back({false, false, false});
    }
    NavTruth& nav = aux_.nav[index];
    if (field == 0) nav.tip_in_em = point;
    if (field == 1) nav.tip_in_ct = point;
    if (field == 2) nav.course_tip_in_ct = point;
    if (field < 3) seen_[index][field] = true;
  }

  void StartBlock(std::optional<Rigid3>* slot) {
    FinishBlock();
    block_ = RegistrationBlock();
    block_.slot = slot;
    block_.header_line = line_number();
  }

  void FinishBlock() {
    if (block_.slot == nullptr) return;
    for (bool have : block_.have) {
      if (!have) {
        reader_.Fail("the registration block of line " +
                     std::to_string(block_.header_line) +
                     " is incomplete; expected lines P, R*x, R*y, R*z = x, "
                     "y, z");
      }
    }
    Eigen::Matrix3d rotation;
    for (int c = 0; c < 3; ++c) rotation.col(c) = block_.parts[c + 1];
    const double off =
        (rotation.transpose() * rotation - Eigen::Matrix3d::Identity())
            .cwiseAbs()
            .maxCoeff();
    if (off > kRotationTolerance || rotation.determinant() <= 0.0) {
      reader_.Fail("the registration block of line " +
                   std::to_string(block_.header_line) +
                   " is not a rotation (columns R*x, R*y, R*z must be "
                   "orthonormal within 1e-3 and right-handed)");
    }
    *block_.slot = MakeRigid(rotation, block_.parts[0]);
    block_.slot = nullptr;
  }

  long long line_number() const { return line_count_; }

  TextReader reader_;
  Auxiliary2 aux_;
  std::vector<std::array<bool, 3>> seen_;
  RegistrationBlock block_;
  long long line_count_ = 0;
};

}  // namespace

PointCloud ReadCtFiducials(const std::string& path) {
  return ReadPointList(path, "N_B, NAME", "b_j");
}

void WriteCtFiducials(const std::string& path, const PointCloud& fiducials) {
  WritePointList(path, fiducials);
}

std::vector<PointCloud> ReadEmFiducials(const std::string& path) {
  return ReadPointFrames(path, {"N_G, N_B, NAME", "N_G * N_B", "G_j"});
}

void WriteEmFiducials(const std::string& path,
                      const std::vector<PointCloud>& frames) {
  WritePointFrames(path, frames);
}

std::vector<PointCloud> ReadEmNav(const std::string& path) {
  return ReadPointFrames(path,
                         {"N_G, N_frames, NAME", "N_G * N_frames", "G_j"});
}

void WriteEmNav(const std::string& path,
                const std::vector<PointCloud>& frames) {
  WritePointFrames(path, frames);
}

PointCloud ReadOutput2(const std::string& path) {
  return ReadPointList(path, "N_frames, NAME", "tip in CT");
}

void WriteOutput2(const std::string& path, const PointCloud& tips_in_ct) {
  WritePointList(path, tips_in_ct);
}

std::string Output2Text(const std::string& path, const PointCloud& tips_in_ct) {
  return PointListText(path, tips_in_ct);
}

Auxiliary2 ReadAuxiliary2(const std::string& path) {
  return Auxiliary2Parser(path).Parse();
}

void WriteAuxiliary2(const std::string& path, const Auxiliary2& auxiliary) {
  std::string out = BaseName(path) + "\n";
  for (size_t k = 0; k < auxiliary.nav.size(); ++k) {
    const NavTruth& nav = auxiliary.nav[k];
    const std::string index = std::to_string(k);
    out += index + " WRT CT: " + FormatPoint(nav.tip_in_ct);
    out += index + " WRT world: " + FormatPoint(nav.tip_in_em);
    if (nav.course_tip_in_ct) {
      out += index + " Est WRT CT: " + FormatPoint(*nav.course_tip_in_ct);
    }
  }
  const auto block = [&out](const char* title,
                            const std::optional<Rigid3>& transform) {
    if (!transform) return;
    char buffer[128];
    out += std::string(title) + "\n";
    const Vec3 p = transform->translation();
    std::snprintf(buffer, sizeof(buffer), "   P   = %.4f, %.4f, %.4f\n", p.x(),
                  p.y(), p.z());
    out += buffer;
    const char* names[3] = {"R*x", "R*y", "R*z"};
    for (int c = 0; c < 3; ++c) {
      const Vec3 col = transform->linear().col(c);
      std::snprintf(buffer, sizeof(buffer), "   %s = %.12f, %.12f, %.12f\n",
                    names[c], col.x(), col.y(), col.z());
      out += buffer;
    }
  };
  block("Estimated Registration", auxiliary.course_ct_to_em);
  block("RegistrationError FregInv*EstFreg",
        auxiliary.course_registration_error);
  WriteFileAtomically(path, out);
}

}  // namespace ciscal
