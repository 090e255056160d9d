#include <gflags/gflags.h>

#include "apps/app_main.h"
#include "apps/pivot_flags.h"

namespace {
const ciscal::CalibrationOptions kDefaults;
}  // namespace

DEFINE_string(empivot, "", "EM pivot recording (PA1 empivot format).");
DEFINE_string(optpivot, "",
              "Optical pivot recording (PA1 optpivot format); needs "
              "--calbody. The post is reported in EM base coordinates.");
DEFINE_string(calbody, "",
              "Calibration body (PA1 calbody format) whose EM base markers "
              "d_i define the EM base frame for --optpivot.");
DEFINE_string(calreadings, "",
              "Calibration readings (PA1 calreadings format): with --calbody, "
              "fits an EM distortion correction and applies it to --empivot "
              "before the calibration.");
DEFINE_string(poses, "",
              "A pose recording (file or folder): 4x4 matrices, a PLUS "
              "sequence (.mha/.nrrd) or an NDI-style CSV.");
DEFINE_string(pose_format, "auto",
              ciscal::HelpText("Format of --poses: " +
                               ciscal::PoseFormatNames() +
                               " (auto: from the path)."));
DEFINE_string(tool, "",
              "NDI ToolTracker CSV: the tool to calibrate, a part of its "
              "name, port or serial number (needed when the file holds "
              "several).");
DEFINE_string(transform, "",
              "PLUS sequences: the transform to read, e.g. StylusToReference "
              "(empty: the only one in the file).");
DEFINE_string(spin, "",
              "A spin recording of the same tool (read as --poses): the tool "
              "twisted about its shaft with the tip in a divot. Its shaft "
              "axis and the pivot's tip give the full tool-tip frame (PLUS's "
              "convention: -Z from the tip toward the marker origin), which "
              "--output then writes.");
DEFINE_double(min_spin_deg, kDefaults.spin.min_spin_deg,
              "--spin: the smallest twist about the shaft accepted.");

namespace ciscal {

PivotRecordingSource RecordingSourceFromFlags() {
  PivotRecordingSource source;
  source.empivot = FLAGS_empivot;
  source.optpivot = FLAGS_optpivot;
  source.calbody = FLAGS_calbody;
  source.calreadings = FLAGS_calreadings;
  source.poses = FLAGS_poses;
  source.pose.format = ParsePoseFormat(FLAGS_pose_format);
  source.pose.transform_name = FLAGS_transform;
  source.pose.tool = FLAGS_tool;
  source.spin = FLAGS_spin;
  return source;
}

void RecordingOptionsFromFlags(CalibrationOptions* options) {
  options->spin.min_spin_deg = FLAGS_min_spin_deg;
}

}  // namespace ciscal
