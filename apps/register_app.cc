// register_app: paired-point (landmark) registration, moving onto fixed,
// with FRE, per-point and leave-one-out residuals and predicted TRE.

#include <gflags/gflags.h>

#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "apps/app_main.h"
#include "ciscal/calib/landmark_options.h"
#include "ciscal/core/calibration_writers.h"
#include "ciscal/core/error.h"
#include "ciscal/core/json_util.h"
#include "ciscal/core/point_list_io.h"
#include "ciscal/core/string_util.h"
#include "ciscal/core/text_reader.h"
#include "ciscal/solvers/optim/robust_loss.h"
#include "ciscal/solvers/registration/landmark_registration.h"

namespace {
const ciscal::RegistrationRequest kRequest;
}  // namespace

DEFINE_string(moving, "",
              "Landmarks to move (e.g. digitized with a tracked stylus): CSV "
              "x,y,z or label,x,y,z; 3D Slicer .fcsv or .mrk.json; or a JSON "
              "with \"posts\": [[x,y,z], ...].");
DEFINE_string(fixed, "", "The same landmarks in the fixed (model) frame.");
DEFINE_string(registration, kRequest.registration.c_str(),
              "Closed form: horn or svd.");
DEFINE_bool(refine, kRequest.refine,
            "Refine the closed form with Ceres: the robust --loss, weighted "
            "by --covariances when given.");
DEFINE_string(loss, kRequest.loss.c_str(),
              "Loss of --refine: trivial, huber, softl1, cauchy, arctan, "
              "tolerant, tukey.");
DEFINE_double(loss_scale, kRequest.loss_scale_mm,
              "Residual (mm) at which --loss departs from least squares.");
DEFINE_string(covariances, "",
              "Per-pair localisation covariances: per line [label,] sigma | "
              "sx,sy,sz | xx,xy,xz,yy,yz,zz (mm, mm^2; fixed coordinates; "
              "both points' errors together).");
DEFINE_double(fle_mm, kRequest.fle_mm,
              "RMS fiducial localisation error (sqrt(3) sigma) for the "
              "isotropic TRE; 0 estimates it from the FRE.");
DEFINE_string(targets, "",
              "Points (any --moving format) at which to predict the TRE.");
DEFINE_string(targets_frame, kRequest.targets_frame.c_str(),
              "Frame of --targets: fixed or moving.");
DEFINE_bool(
    exclude_outliers, kRequest.exclude_outliers,
    "Exclude, one at a time, the pair whose leave-one-out residual "
    "(scaled by its expected size for the geometry) exceeds "
    "--outlier_factor times the median, while 5 or more pairs "
    "remain (ciscal/solvers/registration/registration_leave_one_out.h).");
DEFINE_double(outlier_factor, kRequest.outlier_factor,
              "Factor of --exclude_outliers.");
DEFINE_string(format, "text", "Output: text (for people) or json.");
DEFINE_string(output, "",
              "Write the moving-to-fixed transform to FILE: a 4x4 matrix "
              "(.txt, .4x4), an ITK/3D Slicer transform (.tfm), a PLUS "
              "<Transform> (.xml) or the JSON report (.json).");
DEFINE_string(output_format, "",
              ciscal::HelpText("Format of --output: " +
                               ciscal::CalibrationFormatNames() +
                               " (default: from the extension)."));
DEFINE_string(from_frame, "Moving", "PLUS frame names in --output: From.");
DEFINE_string(to_frame, "Fixed", "... and To.");

namespace ciscal {
namespace {

std::string Describe(const PointList& list) {
  std::string text = list.source + " (" + PointListFormatName(list.format) +
                     ", " + std::to_string(list.points.size()) + " points, " +
                     (list.labels.empty() ? "unlabelled" : "labelled") +
                     ", coordinates " + list.coordinates + ")";
  for (const std::string& note : list.notes) text += "; " + note;
  return text;
}

// The pair's name: its label, or its number (1-based) by order.
std::string PairName(const LandmarkRegistration& r, int pair) {
  return r.by_label ? r.pairs[pair].label : "#" + std::to_string(pair + 1);
}

std::string MethodText(const LandmarkRegistrationOptions& options,
                       const LandmarkRegistration& r) {
  const PointRegistrationOptions& o = options.registration;
  std::string text = RegistrationMethodName(o.method);
  text += " (closed form)";
  if (o.refine) {
    text +=
        StringPrintf(", refined with Ceres (loss %s, scale %g mm%s)",
                     LossTypeToString(o.refine_options.loss.type),
                     o.refine_options.loss.scale_mm,
                     r.weighted ? ", weighted by the inverse covariances" : "");
    if (r.fit.solver) {
      text += StringPrintf("; %d iterations, %s", r.fit.solver->iterations,
                           r.fit.solver->usable ? "usable" : "NOT usable");
    }
  }
  return text;
}

std::string FleText(const LandmarkRegistration& r) {
  return r.fle_estimated ? StringPrintf(
                               "FLE RMS %.4f mm, estimated from the FRE as "
                               "FRE / sqrt(1 - 2/N)",
                               r.fle_rms_mm)
                         : StringPrintf("FLE RMS %.4f mm, given", r.fle_rms_mm);
}

std::string TextReport(const PointList& moving, const PointList& fixed,
                       const LandmarkRegistrationOptions& options,
                       const LandmarkRegistration& r) {
  std::ostringstream out;
  out << "moving   " << Describe(moving) << "\n";
  out << "fixed    " << Describe(fixed) << "\n";
  out << "pairs    " << r.pairs.size()
      << (r.by_label ? " by label" : " by order");
  if (!r.unpaired_moving.empty()) {
    out << "; unpaired in moving: " << Join(r.unpaired_moving);
  }
  if (!r.unpaired_fixed.empty()) {
    out << "; unpaired in fixed: " << Join(r.unpaired_fixed);
  }
  out << "\nmethod   " << MethodText(options, r) << "\n";
  const Eigen::Matrix4d m = r.fit.moving_to_fixed.matrix();
  out << "moving_to_fixed (4x4, mm)\n";
  for (int row = 0; row < 4; ++row) {
    out << StringPrintf("  %12.6f %12.6f %12.6f %12.4f\n", m(row, 0), m(row, 1),
                        m(row, 2), m(row, 3));
  }
  out << StringPrintf("FRE      RMS %.4f mm over %d pairs", r.fit.fre_rms_mm,
                      static_cast<int>(r.exclusion.kept.size()))
      << (r.fle_estimated
              ? std::string(" (the FLE below is estimated from it)")
              : StringPrintf(" (predicted %.4f mm for the FLE below)",
                             r.predicted_fre_rms_mm))
      << "\n";
  out << "pair     residual_mm  leave_one_out_mm\n";
  for (size_t k = 0; k < r.exclusion.kept.size(); ++k) {
    const std::optional<double>& loo = r.leave_one_out_mm[k];
    out << StringPrintf("  %-8s %9.4f  %s\n",
                        PairName(r, r.exclusion.kept[k]).c_str(),
                        r.fit.residuals_mm[k],
                        loo ? StringPrintf("%9.4f", *loo).c_str()
                            : "      n/a (the others are too few or "
                              "collinear)");
  }
  if (!r.fit.rejected_points.empty()) {
    std::vector<std::string> names;
    for (int k : r.fit.rejected_points) {
      names.push_back(PairName(r, r.exclusion.kept[k]));
    }
    out << "rejected by the loss (weight < 0.5): " << Join(names) << "\n";
  }
  if (options.exclude_outliers) {
    out << StringPrintf(
        "outliers rule: leave-one-out residual, scaled by its expected size "
        "for the geometry, > %g x their median (and > %g mm), one at a time "
        "while %d or more pairs remain; excluded %d",
        options.outlier_rule.factor, options.outlier_rule.floor_mm,
        options.outlier_rule.min_points,
        static_cast<int>(r.exclusion.excluded.size()));
    for (size_t e = 0; e < r.exclusion.excluded.size(); ++e) {
      out << StringPrintf(
          "%s %s (%.4f mm, %.2f x the median)", e == 0 ? ":" : ",",
          PairName(r, r.exclusion.excluded[e]).c_str(),
          r.exclusion.excluded_residual_mm[e], r.exclusion.excluded_ratio[e]);
    }
    out << "\n";
  }
  out << FleText(r) << "\n";
  if (!r.targets.empty()) {
    const bool anisotropic = r.targets[0].covariance_mm2.has_value();
    out << "target   x y z (fixed, mm)                      TRE RMS (FWM 1998, "
           "isotropic)"
        << (anisotropic ? "  TRE RMS (Danilchenko-Fitzpatrick 2011, "
                          "covariances)  sigma x y z"
                        : "")
        << "\n";
    for (size_t t = 0; t < r.targets.size(); ++t) {
      const TargetPrediction& p = r.targets[t];
      out << StringPrintf(
          "  %-8s %10.3f %10.3f %10.3f   %9.4f mm",
          (p.label.empty() ? "#" + std::to_string(t + 1) : p.label).c_str(),
          p.fixed_mm.x(), p.fixed_mm.y(), p.fixed_mm.z(), p.tre_rms_mm);
      if (p.covariance_mm2) {
        const Vec3 sigma = p.covariance_mm2->diagonal().cwiseSqrt();
        out << StringPrintf("                 %9.4f mm  %.4f %.4f %.4f",
                            p.tre_rms_anisotropic_mm, sigma.x(), sigma.y(),
                            sigma.z());
      }
      out << "\n";
    }
  }
  return out.str();
}

std::string JsonOptional(const std::optional<double>& value) {
  return value ? JsonNumber(*value) : "null";
}

std::string JsonMatrix(const Eigen::Matrix3d& m) {
  std::vector<std::string> rows;
  for (int row = 0; row < 3; ++row) rows.push_back(JsonArray(Vec3(m.row(row))));
  return "[" + Join(rows) + "]";
}

std::string JsonReport(const PointList& moving, const PointList& fixed,
                       const LandmarkRegistrationOptions& options,
                       const LandmarkRegistration& r) {
  std::ostringstream out;
  out << "{\n";
  const auto field = [&out](const std::string& name, const std::string& value,
                            bool last = false) {
    out << "  " << JsonString(name) << ": " << value << (last ? "\n" : ",\n");
  };
  const auto list = [&](const PointList& l) {
    return "{\"file\": " + JsonString(l.source) +
           ", \"format\": " + JsonString(PointListFormatName(l.format)) +
           ", \"points\": " + std::to_string(l.points.size()) +
           ", \"coordinates\": " + JsonString(l.coordinates) +
           ", \"notes\": " + JsonArray(l.notes) + "}";
  };
  field("moving", list(moving));
  field("fixed", list(fixed));
  field("pairing", JsonString(r.by_label ? "label" : "order"));
  field("unpaired_moving", JsonArray(r.unpaired_moving));
  field("unpaired_fixed", JsonArray(r.unpaired_fixed));
  const PointRegistrationOptions& o = options.registration;
  field("registration", JsonString(RegistrationMethodName(o.method)));
  field("refine", o.refine ? "true" : "false");
  field("loss",
        JsonString(o.refine ? LossTypeToString(o.refine_options.loss.type)
                            : "trivial"));
  field("loss_scale_mm", JsonNumber(o.refine_options.loss.scale_mm));
  field("weighted", r.weighted ? "true" : "false");
  if (r.fit.solver) {
    field("solver_usable", r.fit.solver->usable ? "true" : "false");
    field("solver_iterations", std::to_string(r.fit.solver->iterations));
  }
  const Eigen::Matrix4d m = r.fit.moving_to_fixed.matrix();
  std::vector<std::string> rows;
  for (int row = 0; row < 4; ++row) {
    rows.push_back(JsonArray(
        std::vector<double>{m(row, 0), m(row, 1), m(row, 2), m(row, 3)}));
  }
  field("moving_to_fixed", "[" + Join(rows) + "]");
  std::vector<std::string> names, loo;
  for (size_t k = 0; k < r.exclusion.kept.size(); ++k) {
    names.push_back(PairName(r, r.exclusion.kept[k]));
    loo.push_back(JsonOptional(r.leave_one_out_mm[k]));
  }
  field("pairs", JsonArray(names));
  field("fre_rms_mm", JsonNumber(r.fit.fre_rms_mm));
  field("residuals_mm", JsonArray(r.fit.residuals_mm));
  field("leave_one_out_mm", "[" + Join(loo) + "]");
  std::vector<std::string> rejected, excluded;
  for (int k : r.fit.rejected_points) {
    rejected.push_back(PairName(r, r.exclusion.kept[k]));
  }
  for (int e : r.exclusion.excluded) excluded.push_back(PairName(r, e));
  field("rejected_by_loss", JsonArray(rejected));
  field("exclude_outliers", options.exclude_outliers ? "true" : "false");
  field("excluded", JsonArray(excluded));
  field("excluded_leave_one_out_mm",
        JsonArray(r.exclusion.excluded_residual_mm));
  field("excluded_ratio_to_median", JsonArray(r.exclusion.excluded_ratio));
  field("fle_rms_mm", JsonNumber(r.fle_rms_mm));
  field("fle_estimated", r.fle_estimated ? "true" : "false");
  field("predicted_fre_rms_mm", JsonNumber(r.predicted_fre_rms_mm));
  std::vector<std::string> targets;
  for (const TargetPrediction& p : r.targets) {
    std::string t = "{\"label\": " + JsonString(p.label) +
                    ", \"fixed_mm\": " + JsonArray(p.fixed_mm) +
                    ", \"tre_rms_mm\": " + JsonNumber(p.tre_rms_mm);
    if (p.covariance_mm2) {
      t += ", \"tre_rms_anisotropic_mm\": " +
           JsonNumber(p.tre_rms_anisotropic_mm) +
           ", \"tre_covariance_mm2\": " + JsonMatrix(*p.covariance_mm2);
    }
    targets.push_back(t + "}");
  }
  field("targets",
        targets.empty() ? "[]" : "[\n    " + Join(targets, ",\n    ") + "\n  ]",
        /*last=*/true);
  out << "}\n";
  return out.str();
}

int Run(const std::vector<std::string>& args) {
  if (!args.empty()) {
    throw InputError("unexpected argument \"" + args[0] + "\" (see --help)");
  }
  if (FLAGS_moving.empty() || FLAGS_fixed.empty()) {
    throw InputError("give --moving=FILE and --fixed=FILE (see --help)");
  }
  if (FLAGS_format != "text" && FLAGS_format != "json") {
    throw InputError("unknown --format \"" + FLAGS_format +
                     "\"; valid: text, json");
  }
  RegistrationRequest request;
  request.registration = FLAGS_registration;
  request.refine = FLAGS_refine;
  request.loss = FLAGS_loss;
  request.loss_scale_mm = FLAGS_loss_scale;
  request.exclude_outliers = FLAGS_exclude_outliers;
  request.outlier_factor = FLAGS_outlier_factor;
  request.fle_mm = FLAGS_fle_mm;
  request.targets_frame = FLAGS_targets_frame;
  const LandmarkRegistrationOptions options =
      MakeLandmarkRegistrationOptions(request);

  std::vector<std::string> inputs = {FLAGS_moving, FLAGS_fixed};
  for (const std::string* flag : {&FLAGS_covariances, &FLAGS_targets}) {
    if (!flag->empty()) inputs.push_back(*flag);
  }
  std::optional<CalibrationFormat> output_format;
  if (!FLAGS_output.empty()) {
    output_format = FLAGS_output_format.empty()
                        ? CalibrationFormatFromPath(FLAGS_output)
                        : ParseCalibrationFormat(FLAGS_output_format);
    RefuseToOverwriteInput(FLAGS_output, inputs);
    if (*output_format != CalibrationFormat::kJson) {
      RegistrationTransform probe;  // checks the frame names now
      probe.from_frame = FLAGS_from_frame;
      probe.to_frame = FLAGS_to_frame;
      FormatRegistration(*output_format, probe);
    }
  } else if (!FLAGS_output_format.empty()) {
    throw InputError("--output_format needs --output=FILE");
  }

  const PointList moving = ReadPointList(FLAGS_moving);
  const PointList fixed = ReadPointList(FLAGS_fixed);
  std::optional<PointCovariances> covariances;
  if (!FLAGS_covariances.empty()) {
    covariances = ReadPointCovariances(FLAGS_covariances);
  }
  std::optional<PointList> targets;
  if (!FLAGS_targets.empty()) targets = ReadPointList(FLAGS_targets);
  const LandmarkRegistration result =
      RegisterLandmarks(moving, fixed, covariances ? &*covariances : nullptr,
                        targets ? &*targets : nullptr, options);

  const std::string json = JsonReport(moving, fixed, options, result);
  std::cout << (FLAGS_format == "json"
                    ? json
                    : TextReport(moving, fixed, options, result));
  if (output_format) {
    std::string content = json;
    if (*output_format != CalibrationFormat::kJson) {
      RegistrationTransform transform;
      transform.moving_to_fixed = result.fit.moving_to_fixed;
      transform.error_mm = result.fit.fre_rms_mm;
      transform.from_frame = FLAGS_from_frame;
      transform.to_frame = FLAGS_to_frame;
      transform.date = CurrentPlusDate();
      transform.source = FLAGS_moving + " onto " + FLAGS_fixed;
      content = FormatRegistration(*output_format, transform);
    }
    WriteCalibrationOutput(FLAGS_output, content, inputs);
    // On stderr, so that stdout stays the report (e.g. one JSON object).
    std::cerr << "transform written to " << FLAGS_output << " ("
              << CalibrationFormatName(*output_format) << ")\n";
  }
  return 0;
}

}  // namespace
}  // namespace ciscal

int main(int argc, char** argv) {
  return ciscal::AppMain(
      argc, argv,
      "Paired-point (landmark) registration of --moving onto --fixed, with "
      "FRE, per-point and leave-one-out residuals and predicted TRE.\n"
      "Usage: register_app --moving=FILE --fixed=FILE "
      "[--registration=horn|svd]\n"
      "       [--refine [--loss=NAME --loss_scale=MM]] [--covariances=FILE] "
      "[--fle_mm=RMS]\n"
      "       [--targets=FILE [--targets_frame=fixed|moving]] "
      "[--exclude_outliers [--outlier_factor=3]]\n"
      "       [--format=text|json] [--output=FILE "
      "[--output_format=matrix|itk-tfm|plus-xml|json]\n"
      "        [--from_frame=Moving --to_frame=Fixed]]",
      ciscal::Run);
}
