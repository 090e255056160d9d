#include "ciscal/core/calibration_writers.h"

#include <glog/logging.h>

#include <cctype>
#include <cstdio>
#include <ctime>
#include <filesystem>

#include "ciscal/core/error.h"
#include "ciscal/core/file_util.h"
#include "ciscal/core/pa1_io.h"
#include "ciscal/core/pose_io_internal.h"
#include "ciscal/core/text_reader.h"

namespace ciscal {
namespace {

using pose_io_internal::EndsWith;
using pose_io_internal::Lower;

// Enough digits that a tip survives the text to 1e-6 mm and far beyond.
std::string Number(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%.17g", value == 0.0 ? 0.0 : value);
  return buffer;
}

std::string Numbers(const std::vector<double>& values) {
  std::string text;
  for (double value : values) text += (text.empty() ? "" : " ") + Number(value);
  return text;
}

std::string RotationNote(const TipCalibration& calibration) {
  return calibration.rotation_calibrated
             ? "rotation: calibrated from a spin recording (PLUS's "
               "convention: -Z along the shaft from the tip toward the marker "
               "origin, X the tool's X across the shaft)"
             : "rotation: identity (pivot calibration gives the tip position "
               "only; no shaft direction was calibrated)";
}

// `text` on one line: control characters shown as '?'.
std::string OneLine(const std::string& text) {
  std::string out;
  for (char c : text) {
    const unsigned char u = static_cast<unsigned char>(c);
    out += u < 0x20 || u == 0x7f ? '?' : c;
  }
  return out;
}

// `text` on one line and safe inside an XML comment or attribute value.
std::string XmlSafe(const std::string& text) {
  std::string out;
  for (char c : OneLine(text)) {
    if (c == '&') {
      out += "&amp;";
    } else if (c == '<') {
      out += "&lt;";
    } else if (c == '>') {
      out += "&gt;";
    } else if (c == '"') {
      out += "&quot;";
    } else if (c == '-' && !out.empty() && out.back() == '-') {
      out += " -";  // "--" may not appear in a comment
    } else {
      out += c;
    }
  }
  return out;
}

void CheckFrameName(const std::string& name) {
  if (name.empty() || !std::isupper(static_cast<unsigned char>(name[0])) ||
      name.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvw"
                             "xyz0123456789") != std::string::npos) {
    throw InputError("frame name " + QuoteForMessage(name) +
                     ": expected a PLUS coordinate frame name (letters and "
                     "digits, starting with a capital, e.g. StylusTip)");
  }
}

// PLUS's <Transform> element after the XML comment `comment`.
std::string PlusTransformElement(const std::string& comment,
                                 const Rigid3& transform,
                                 const std::string& from_frame,
                                 const std::string& to_frame, double error_mm,
                                 const std::string& date) {
  CheckFrameName(from_frame);
  CheckFrameName(to_frame);
  const Eigen::Matrix4d m = transform.matrix();
  std::vector<double> entries;
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 4; ++col) entries.push_back(m(row, col));
  }
  return "<!-- " + comment + " -->\n" + "<Transform From=\"" + from_frame +
         "\" To=\"" + to_frame + "\"\n  Matrix=\"" + Numbers(entries) +
         "\"\n  Error=\"" + Number(error_mm) + "\" Date=\"" + XmlSafe(date) +
         "\" />\n";
}

std::string PlusXml(const TipCalibration& c) {
  return PlusTransformElement(
      "ciscal pivot calibration" +
          (c.source.empty() ? "" : " of " + XmlSafe(c.source)) + "; " +
          RotationNote(c) + "; Error: RMS residual in mm",
      TipToTool(c), c.from_frame, c.to_frame, c.error_mm, c.date);
}

// The transform part of an ITK transform file for Slicer to load `t` as a
// to-parent transform (see FormatCalibration).
std::string ItkTransformBody(const Rigid3& t) {
  const Eigen::Matrix4d lps_ras = Eigen::Vector4d(-1, -1, 1, 1).asDiagonal();
  const Eigen::Matrix4d m = lps_ras * t.inverse().matrix() * lps_ras;
  std::vector<double> parameters;
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) parameters.push_back(m(row, col));
  }
  for (int row = 0; row < 3; ++row) parameters.push_back(m(row, 3));
  return "#Transform 0\n"
         "Transform: AffineTransform_double_3_3\n"
         "Parameters: " +
         Numbers(parameters) + "\n" + "FixedParameters: 0 0 0\n";
}

// The 4 rows of `t`'s matrix.
std::string MatrixRows(const Rigid3& t) {
  const Eigen::Matrix4d m = t.matrix();
  std::string text;
  for (int row = 0; row < 4; ++row) {
    text += Numbers({m(row, 0), m(row, 1), m(row, 2), m(row, 3)}) + "\n";
  }
  return text;
}

std::string ItkTfm(const TipCalibration& c) {
  return "#Insight Transform File V1.0\n"
         "# ciscal pivot calibration, " +
         c.from_frame + "To" + c.to_frame +
         (c.source.empty() ? "" : " from " + OneLine(c.source)) + "\n" + "# " +
         RotationNote(c) + "\n" + "# Tip " +
         Numbers({c.tip_mm.x(), c.tip_mm.y(), c.tip_mm.z()}) +
         " mm in the tool frame; RMS residual " + Number(c.error_mm) +
         " mm.\n"
         "# As ITK stores transforms: LPS coordinates and the resampling\n"
         "# (from parent) direction, i.e. C T^-1 C with T the tip-to-tool\n"
         "# transform and C = diag(-1,-1,1); 3D Slicer loads it as T.\n" +
         ItkTransformBody(TipToTool(c));
}

std::string MatrixText(const TipCalibration& c) {
  return MatrixRows(TipToTool(c)) +
         "# ciscal pivot calibration: " + c.from_frame + "To" + c.to_frame +
         " (tip to tool, mm)" +
         (c.source.empty() ? "" : " from " + OneLine(c.source)) + "\n# " +
         RotationNote(c) + "\n# RMS residual " + Number(c.error_mm) + " mm\n";
}

std::string RegistrationName(const RegistrationTransform& r) {
  return r.from_frame + "To" + r.to_frame;
}
std::string RegistrationSource(const RegistrationTransform& r) {
  return r.source.empty() ? "" : " of " + OneLine(r.source);
}
std::string RegistrationFre(const RegistrationTransform& r) {
  return "FRE (RMS residual) " + Number(r.error_mm) + " mm";
}

std::string PlusXmlRegistration(const RegistrationTransform& r) {
  return PlusTransformElement(
      "ciscal point registration" +
          (r.source.empty() ? "" : " of " + XmlSafe(r.source)) +
          "; moving to fixed; Error: FRE (RMS residual) in mm",
      r.moving_to_fixed, r.from_frame, r.to_frame, r.error_mm, r.date);
}

std::string ItkTfmRegistration(const RegistrationTransform& r) {
  return "#Insight Transform File V1.0\n# ciscal point registration, " +
         RegistrationName(r) + RegistrationSource(r) + "\n# " +
         RegistrationFre(r) +
         ".\n"
         "# As ITK stores transforms: LPS coordinates and the resampling\n"
         "# (from parent) direction, i.e. C T^-1 C with T the moving-to-\n"
         "# fixed transform and C = diag(-1,-1,1); 3D Slicer loads it as "
         "T.\n" +
         ItkTransformBody(r.moving_to_fixed);
}

std::string MatrixRegistration(const RegistrationTransform& r) {
  return MatrixRows(r.moving_to_fixed) +
         "# ciscal point registration: " + RegistrationName(r) +
         " (moving to fixed, mm)" + RegistrationSource(r) + "\n# " +
         RegistrationFre(r) + "\n";
}

}  // namespace

std::string CurrentPlusDate() {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char buffer[32];
  std::strftime(buffer, sizeof(buffer), "%m%d%y_%H%M%S", &local);
  return buffer;
}

Rigid3 TipToTool(const TipCalibration& calibration) {
  return MakeRigid(calibration.rotation, calibration.tip_mm);
}

std::string FormatCalibration(CalibrationFormat format,
                              const TipCalibration& calibration) {
  CHECK(calibration.rotation_calibrated ||
        calibration.rotation == Eigen::Matrix3d::Identity())
      << "an uncalibrated tip rotation must be the identity";
  const CalibrationFormatInfo& info = FindCalibrationFormat(format);
  CHECK(info.tip != nullptr)
      << "FormatCalibration: the JSON report is the app's";
  return info.tip(calibration);
}

std::string FormatRegistration(CalibrationFormat format,
                               const RegistrationTransform& registration) {
  const CalibrationFormatInfo& info = FindCalibrationFormat(format);
  CHECK(info.registration != nullptr)
      << "FormatRegistration: the JSON report is the app's";
  return info.registration(registration);
}

const std::vector<CalibrationFormatInfo>& CalibrationFormats() {
  static const std::vector<CalibrationFormatInfo> kFormats = {
      {CalibrationFormat::kPlusXml,
       "plus-xml",
       "a PLUS device set's <Transform> element",
       {".xml"},
       PlusXml,
       PlusXmlRegistration},
      {CalibrationFormat::kItkTfm,
       "itk-tfm",
       "an ITK transform file, as 3D Slicer loads it",
       {".tfm"},
       ItkTfm,
       ItkTfmRegistration},
      {CalibrationFormat::kMatrix,
       "matrix",
       "a 4x4 text matrix (scikit-surgery, NifTK)",
       {".txt", ".4x4"},
       MatrixText,
       MatrixRegistration},
      {CalibrationFormat::kJson,
       "json",
       "the JSON report",
       {".json"},
       nullptr,
       nullptr},
  };
  return kFormats;
}

const CalibrationFormatInfo& FindCalibrationFormat(CalibrationFormat format) {
  for (const CalibrationFormatInfo& info : CalibrationFormats()) {
    if (info.format == format) return info;
  }
  LOG(FATAL) << "no row of CalibrationFormats() for "
             << static_cast<int>(format);
}

std::string CalibrationFormatNames(const std::string& separator,
                                   const std::string& last) {
  std::string names;
  const std::vector<CalibrationFormatInfo>& formats = CalibrationFormats();
  for (size_t i = 0; i < formats.size(); ++i) {
    if (i > 0) {
      names += i + 1 == formats.size() && !last.empty() ? last : separator;
    }
    names += formats[i].name;
  }
  return names;
}

CalibrationFormat ParseCalibrationFormat(const std::string& name) {
  for (const CalibrationFormatInfo& info : CalibrationFormats()) {
    if (name == info.name) return info.format;
  }
  throw InputError("unknown output format " + QuoteForMessage(name) +
                   "; expected " + CalibrationFormatNames());
}

const char* CalibrationFormatName(CalibrationFormat format) {
  return FindCalibrationFormat(format).name;
}

CalibrationFormat CalibrationFormatFromPath(const std::string& path) {
  const std::string name = Lower(path);
  std::string expected;
  for (const CalibrationFormatInfo& info : CalibrationFormats()) {
    std::string endings;
    for (size_t i = 0; i < info.extensions.size(); ++i) {
      if (EndsWith(name, info.extensions[i])) return info.format;
      endings += (i ? " or " : "") + info.extensions[i];
    }
    expected += endings + " (" + info.name + "), ";
  }
  throw InputError(path +
                   ": cannot tell the output format from the name; expected " +
                   expected + "or a format named (--output_format)");
}

void RefuseToOverwriteInput(const std::string& path,
                            const std::vector<std::string>& inputs) {
  for (const std::string& input : inputs) {
    std::error_code error, canonical_error;
    // Also when neither exists yet (pivot_live's record and report).
    if (path == input || std::filesystem::equivalent(path, input, error) ||
        (std::filesystem::weakly_canonical(path, canonical_error) ==
             std::filesystem::weakly_canonical(input, canonical_error) &&
         !canonical_error)) {
      throw InputError(path + ": is an input of this run (" +
                       QuoteForMessage(input, 200) +
                       "); refusing to overwrite it, choose another output");
    }
  }
}

void WriteCalibrationOutput(const std::string& path, const std::string& content,
                            const std::vector<std::string>& inputs) {
  RefuseToOverwriteInput(path, inputs);
  WriteFileAtomically(path, content);
}

}  // namespace ciscal
