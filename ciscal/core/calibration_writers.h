#ifndef CISCAL_CORE_CALIBRATION_WRITERS_H_
#define CISCAL_CORE_CALIBRATION_WRITERS_H_

#include <string>
#include <vector>

#include "ciscal/core/point_cloud.h"

namespace ciscal {

// Writers of a tool-tip calibration in the formats of the software that
// uses it. The calibration is the transform from the tip's frame to the
// tool's (PLUS: StylusTipToStylus): its translation is the tip in the tool
// frame; its rotation is the identity unless a shaft direction was
// calibrated (pivot calibration alone determines no tip orientation), and
// every file says which.

enum class CalibrationFormat {
  kPlusXml,  // PLUS device-set <Transform From= To= Matrix= .../> element
  kItkTfm,   // ITK transform file, as 3D Slicer loads (.tfm)
  kMatrix,   // 4x4 text matrix (scikit-surgery, NifTK)
  kJson,     // the app's JSON report (written by the app, not here)
};

struct TipCalibration {
  Vec3 tip_mm = Vec3::Zero();  // the tip in the tool frame
  // The tip frame's axes in the tool frame.
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  bool rotation_calibrated = false;  // false: `rotation` is the identity
  double error_mm = 0.0;  // the fit's RMS residual (PLUS's Error attribute)
  std::string from_frame = "StylusTip";  // PLUS coordinate frame names
  std::string to_frame = "Stylus";
  std::string date;    // as PLUS writes it, MMDDYY_HHMMSS; see CurrentPlusDate
  std::string source;  // what it was computed from, for the file's comment
};

// The local time as PLUS dates a calibration, e.g. "121226_045959" (12 Dec
// 2026, 04:59:59): the stylus (pivot) calibration stores
// vtkPlusAccurateTimer::GetDateAndTimeString(), strftime "%m%d%y_%H%M%S" in
// local time, in the Date attribute (vtkPlusPivotCalibrationAlgo). PLUS
// reads Date as an opaque string; only a transform saved without one gets
// the repository's "%Y.%m.%d %X" instead.
std::string CurrentPlusDate();

// The tip-to-tool transform of `calibration`.
Rigid3 TipToTool(const TipCalibration& calibration);

// The file's text. kJson is the app's and a contract violation here.
//
// kPlusXml: an XML comment and
//   <Transform From="StylusTip" To="Stylus" Matrix="16 numbers, row-major"
//     Error="..." Date="..." />
// ready to paste into a device set's <CoordinateDefinitions>.
//
// kItkTfm: "#Insight Transform File V1.0", "#Transform 0", "Transform:
// AffineTransform_double_3_3", "Parameters:" (the 3x3 matrix row-major,
// then the translation) and "FixedParameters: 0 0 0" (the centre). ITK
// files hold a transform in LPS coordinates and in the resampling
// direction, "from parent": 3D Slicer reads such a file as the node's
// to-parent transform F = C M^-1 C with C = diag(-1, -1, 1) (LPS <-> RAS)
// and M the file's matrix. So, for Slicer to show the tip-to-tool transform
// T (tool coordinates taken as Slicer's RAS, as PLUS and SlicerIGT send
// them), the file holds M = C T^-1 C.
//
// kMatrix: the 4x4 tip-to-tool matrix, 4 rows of 4 numbers, then '#'
// comment lines (numpy.loadtxt skips them; readers that take the first 16
// numbers stop before them).
std::string FormatCalibration(CalibrationFormat format,
                              const TipCalibration& calibration);

// A point registration (register_app): the moving-to-fixed transform, for
// the same formats. kPlusXml names it From="<from_frame>" To="<to_frame>";
// kItkTfm holds C T^-1 C, so that 3D Slicer applies T to the moving points
// (taken as RAS, as Slicer's markups are); kMatrix is T. Each file's
// comment gives the FRE. kJson is the app's and a contract violation here.
struct RegistrationTransform {
  Rigid3 moving_to_fixed = Rigid3::Identity();
  double error_mm = 0.0;  // FRE, RMS
  std::string from_frame = "Moving";
  std::string to_frame = "Fixed";
  std::string date;  // PLUS's Date, see CurrentPlusDate
  std::string source;
};
std::string FormatRegistration(CalibrationFormat format,
                               const RegistrationTransform& registration);

// The one table of calibration output formats (CalibrationFormats(), in
// calibration_writers.cc): every name, help text, extension rule, error
// message and writer comes from it, so a new format is its writers plus
// one enum value and one row.
struct CalibrationFormatInfo {
  CalibrationFormat format;
  const char* name;                     // --output_format=NAME
  const char* description;              // for help texts
  std::vector<std::string> extensions;  // lower case, ".xml"
  // The writers of a tip calibration and of a registration; null for the
  // JSON report, which the programs write.
  std::string (*tip)(const TipCalibration& calibration);
  std::string (*registration)(const RegistrationTransform& registration);
};
const std::vector<CalibrationFormatInfo>& CalibrationFormats();
const CalibrationFormatInfo& FindCalibrationFormat(CalibrationFormat format);

// "plus-xml, itk-tfm, matrix or json" (with the default separators).
std::string CalibrationFormatNames(const std::string& separator = ", ",
                                   const std::string& last = " or ");
// A name of the table; throws InputError listing them.
CalibrationFormat ParseCalibrationFormat(const std::string& name);
const char* CalibrationFormatName(CalibrationFormat format);
// From the extension, by the table (case-insensitive: .xml -> plus-xml,
// .tfm -> itk-tfm, .txt and .4x4 -> matrix, .json -> json); otherwise
// throws InputError saying to choose the format. (ITK also reads .txt
// transform files; name the format for those.)
CalibrationFormat CalibrationFormatFromPath(const std::string& path);

// Throws InputError when `path` is one of `inputs` (the same file, also
// through another name or a link).
void RefuseToOverwriteInput(const std::string& path,
                            const std::vector<std::string>& inputs);

// Writes `content` to `path` whole or not at all (core's
// WriteFileAtomically); refuses with InputError when `path` is one of
// `inputs` (the same file, also through another name or a link), so a
// calibration never overwrites the recording it came from.
void WriteCalibrationOutput(const std::string& path, const std::string& content,
                            const std::vector<std::string>& inputs);

}  // namespace ciscal

#endif  // CISCAL_CORE_CALIBRATION_WRITERS_H_
