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

// "plus-xml", "itk-tfm", "matrix", "json"; throws InputError listing them.
CalibrationFormat ParseCalibrationFormat(const std::string& name);
const char* CalibrationFormatName(CalibrationFormat format);
// From the extension: .xml -> plus-xml, .tfm -> itk-tfm, .txt and .4x4 ->
// matrix, .json -> json (case-insensitive); otherwise throws InputError
// saying to choose the format. (ITK also reads .txt transform files; name
// the format for those.)
CalibrationFormat CalibrationFormatFromPath(const std::string& path);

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

// The local time as PLUS dates a calibration, e.g. "121226_045959".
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
