#include "apps/pa2_report.h"

#include <algorithm>
#include <cmath>

#include "apps/course_report.h"
#include "ciscal/core/error.h"
#include "ciscal/core/json_util.h"
#include "ciscal/core/string_util.h"

namespace ciscal {
namespace {

std::vector<double> Distances(const PointCloud& a, const PointCloud& b) {
  std::vector<double> distances;
  for (int k = 0; k < a.size(); ++k) {
    distances.push_back((a.point(k) - b.point(k)).norm());
  }
  return distances;
}

}  // namespace

PointCloud TrueTipsInCt(const Auxiliary2& truth) {
  Eigen::Matrix3Xd points(3, truth.nav.size());
  for (size_t k = 0; k < truth.nav.size(); ++k) {
    points.col(k) = truth.nav[k].tip_in_ct;
  }
  return PointCloud(std::move(points));
}

namespace {

// The course's own estimates, when every frame has one.
std::optional<PointCloud> CourseTipsInCt(const Auxiliary2& truth) {
  Eigen::Matrix3Xd points(3, truth.nav.size());
  for (size_t k = 0; k < truth.nav.size(); ++k) {
    if (!truth.nav[k].course_tip_in_ct) return std::nullopt;
    points.col(k) = *truth.nav[k].course_tip_in_ct;
  }
  return PointCloud(std::move(points));
}

double Max(const std::vector<double>& values) {
  return values.empty() ? 0.0 : *std::max_element(values.begin(), values.end());
}

double Rms(const std::vector<double>& values) {
  double sum = 0.0;
  for (double v : values) sum += v * v;
  return values.empty() ? 0.0 : std::sqrt(sum / values.size());
}

}  // namespace

std::string DistortionModelName(const DistortionFit& fit) {
  if (fit.num_frames == 0) return "not corrected";
  if (fit.degree == 0) return "identity (none chosen)";
  return StringPrintf("%s degree %d, ridge %.0e",
                      DistortionDirectionName(fit.model.direction), fit.degree,
                      fit.ridge);
}

Pa2References ReadPa2References(const Pa2Input& input,
                                const std::string& root) {
  Pa2References references;
  if (FileExists(root + "-output1.txt")) {
    references.output1 = ReadOutput1(root + "-output1.txt");
  }
  if (FileExists(root + "-output2.txt")) {
    references.output2 = ReadOutput2(root + "-output2.txt");
  }
  if (FileExists(root + "-auxilliary2.txt")) {
    references.truth = ReadAuxiliary2(root + "-auxilliary2.txt");
  }
  const int frames = static_cast<int>(input.em_nav.size());
  const auto check = [&](const char* kind, int found) {
    if (found != frames) {
      throw InputError(root + "-" + kind + ".txt:1: inconsistent data set: " +
                       std::to_string(found) +
                       " navigation frames but the "
                       "EM-nav has " +
                       std::to_string(frames) + "; they must agree");
    }
  };
  if (references.output2) check("output2", references.output2->size());
  if (references.truth) {
    check("auxilliary2", static_cast<int>(references.truth->nav.size()));
  }
  return references;
}

std::string Pa2ReportText(const Pa2Run& run, const Pa2Result& result,
                          const ErrorBudget& budget,
                          const Pa2References& references) {
  const Pa2Navigation& nav = result.navigation;
  const DistortionFit& fit = result.distortion;
  std::string out;
  if (fit.num_frames > 0) {
    out += DescribeDistortionFit(fit);
    out += StringPrintf(
        "  EM pivot on %zu of %zu frames (all, or those with every marker "
        "inside the model's box); probe markers outside it: %d of %d, up to "
        "%.1f mm\n",
        result.pivot_frames.size(), run.num_pivot_frames,
        result.markers_outside, result.markers_total, result.max_outside_mm);
  } else {
    out += "Distortion: not corrected\n";
  }
  const PivotResult& pivot = nav.em_pivot.pivot;
  out += StringPrintf(
      "EM probe (%s pivot, registration %s): tip %.3f %.3f %.3f mm (probe "
      "frame), post %.3f %.3f %.3f mm, residual RMS %.4f mm\n",
      run.options.pivot_method.c_str(),
      RegistrationMethodName(run.options.calibration.registration),
      pivot.tip.x(), pivot.tip.y(), pivot.tip.z(), pivot.post.x(),
      pivot.post.y(), pivot.post.z(), pivot.rms_mm);
  out +=
      StringPrintf("Registration EM -> CT: FRE RMS %.4f mm over %d fiducials\n",
                   nav.fre_rms_mm, nav.fiducials_in_em.size());
  out += StringPrintf(
      "Error budget: %d Monte Carlo trials per source, seed %llu; "
      "noise sigma per coordinate (estimate, dof -> used%s):\n",
      budget.trials, static_cast<unsigned long long>(budget.seed),
      budget.confidence > 0.0
          ? StringPrintf(", the %.0f%% upper bound", 100 * budget.confidence)
                .c_str()
          : "");
  const auto level = [&out](const char* name, const NoiseLevel& level) {
    out += StringPrintf("  %-34s %.4f mm, %6.0f -> %.4f mm%s\n", name,
                        level.estimate.sigma_mm, level.estimate.dof,
                        level.used_mm, level.given ? " (given)" : "");
  };
  level("EM pivot frames", budget.em_pivot);
  level("EM fiducial and navigation frames", budget.em_probe);
  level("EM calibration C", budget.em_calibration);
  level("optical markers", budget.optical);
  out += StringPrintf("  %-34s %.4f mm (the files' rounding)\n", "CT fiducials",
                      budget.ct_sigma_mm);
  std::vector<double> vs_expected, vs_truth, course_vs_truth;
  std::optional<PointCloud> course;
  if (references.output2) {
    vs_expected = Distances(nav.tips_in_ct, *references.output2);
  }
  if (references.truth) {
    vs_truth = Distances(nav.tips_in_ct, TrueTipsInCt(*references.truth));
    course = CourseTipsInCt(*references.truth);
  }
  // The course's output2 is its estimate; without it, its auxilliary2's.
  if (references.truth && (references.output2 || course)) {
    course_vs_truth =
        Distances(references.output2 ? *references.output2 : *course,
                  TrueTipsInCt(*references.truth));
  }
  out +=
      "nav      tip in CT (mm)            95% radius (mm): fit  pivot   "
      "fids    nav    all  Fitzpatrick TRE  vs output2 vs truth\n";
  int covered = 0;
  for (int k = 0; k < nav.tips_in_ct.size(); ++k) {
    const Vec3 p = nav.tips_in_ct.point(k);
    const PointBudget& b = budget.points[k];
    out += StringPrintf(
        "%3d %9.3f %9.3f %9.3f             %6.3f %6.3f %6.3f %6.3f %6.3f   "
        "%6.3f RMS     ",
        k + 1, p.x(), p.y(), p.z(), b.radius_95_mm[0], b.radius_95_mm[1],
        b.radius_95_mm[2], b.radius_95_mm[3], b.radius_95_mm[4],
        b.fitzpatrick_tre_rms_mm);
    out += vs_expected.empty() ? "        -"
                               : StringPrintf("%9.4f", vs_expected[k]);
    out += vs_truth.empty() ? "        -" : StringPrintf("%9.4f", vs_truth[k]);
    out += "\n";
    if (!vs_truth.empty()) covered += vs_truth[k] <= b.radius_95_mm[4];
  }
  if (!vs_expected.empty()) {
    out +=
        StringPrintf("Against the expected output2: max %.4f mm, RMS %.4f mm\n",
                     Max(vs_expected), Rms(vs_expected));
  }
  if (!vs_truth.empty()) {
    out += StringPrintf(
        "Against the true CT positions (auxilliary2): max %.4f mm, RMS %.4f "
        "mm; inside the predicted 95%% radius: %d of %d\n",
        Max(vs_truth), Rms(vs_truth), covered, nav.tips_in_ct.size());
  }
  if (!course_vs_truth.empty()) {
    out += StringPrintf(
        "  the course's output2 against them: max %.4f mm, RMS %.4f mm "
        "(worst point ours / course's %.3f)\n",
        Max(course_vs_truth), Rms(course_vs_truth),
        Max(vs_truth) / Max(course_vs_truth));
  }
  return out;
}

std::string Pa2ReportJson(const Pa2Run& run, const Pa2Result& result,
                          const ErrorBudget& budget,
                          const Pa2References& references) {
  const Pa2Navigation& nav = result.navigation;
  const DistortionFit& fit = result.distortion;
  std::string out = "{\n";
  const auto field = [&out](const std::string& name, const std::string& value,
                            bool last = false) {
    out += "  " + JsonString(name) + ": " + value + (last ? "\n" : ",\n");
  };
  field("data_set", JsonString(BaseName(run.root)));
  field(
      "registration",
      JsonString(RegistrationMethodName(run.options.calibration.registration)));
  field("pivot_method", JsonString(run.options.pivot_method.c_str()));
  field("loss",
        JsonString(LossTypeToString(run.options.calibration.refine.loss.type)));
  field("distortion_model", JsonString(DistortionModelName(fit)));
  field("distortion_degree", std::to_string(fit.degree));
  field("distortion_ridge", JsonNumber(fit.ridge));
  field("distortion_frames", std::to_string(fit.num_frames));
  field("distortion_uncorrected_rms_mm", JsonNumber(fit.uncorrected_rms_mm));
  field("distortion_fit_rms_mm", JsonNumber(fit.fit_rms_mm));
  field("distortion_cv_rms_mm", JsonNumber(fit.cv_rms_mm));
  field("pivot_frames_used", JsonArray(result.pivot_frames));
  field("markers_outside_calibration_volume",
        std::to_string(result.markers_outside));
  field("max_outside_mm", JsonNumber(result.max_outside_mm));
  field("em_post", JsonArray(result.output1.em_post));
  field("opt_post", JsonArray(result.output1.opt_post));
  field("corrected_em_post", JsonArray(nav.em_pivot.pivot.post));
  field("tip_in_probe", JsonArray(nav.em_pivot.pivot.tip));
  field("fre_rms_mm", JsonNumber(nav.fre_rms_mm));
  field("budget_trials", std::to_string(budget.trials));
  field("budget_seed", std::to_string(budget.seed));
  field("sigma_confidence", JsonNumber(budget.confidence));
  const auto level = [&](const char* name, const NoiseLevel& level) {
    field(name, "{\"estimate_mm\": " + JsonNumber(level.estimate.sigma_mm) +
                    ", \"dof\": " + JsonNumber(level.estimate.dof) +
                    ", \"used_mm\": " + JsonNumber(level.used_mm) +
                    ", \"given\": " + (level.given ? "true" : "false") + "}");
  };
  level("em_pivot_sigma", budget.em_pivot);
  level("em_probe_sigma", budget.em_probe);
  level("em_calibration_sigma", budget.em_calibration);
  level("optical_sigma", budget.optical);
  field("ct_sigma_mm", JsonNumber(budget.ct_sigma_mm));
  std::optional<PointCloud> truth;
  if (references.truth) truth = TrueTipsInCt(*references.truth);
  std::string points = "[";
  for (int k = 0; k < nav.tips_in_ct.size(); ++k) {
    const PointBudget& b = budget.points[k];
    points += std::string(k ? "," : "") +
              "\n    {\"frame\": " + std::to_string(k + 1) +
              ", \"tip_in_ct\": " + JsonArray(nav.tips_in_ct.point(k)) +
              ", \"tip_in_em\": " + JsonArray(nav.tips_in_em.point(k)) +
              ", \"radius_95_mm\": {";
    for (int s = 0; s < kNumErrorSources; ++s) {
      points += std::string(s ? ", " : "") +
                JsonString(ErrorSourceName(static_cast<ErrorSource>(s))) +
                ": " + JsonNumber(b.radius_95_mm[s]);
    }
    points += "}, \"fitzpatrick_tre_rms_mm\": " +
              JsonNumber(b.fitzpatrick_tre_rms_mm);
    if (references.output2) {
      points +=
          ", \"error_vs_output2_mm\": " +
          JsonNumber(
              (nav.tips_in_ct.point(k) - references.output2->point(k)).norm());
    }
    if (truth) {
      points += ", \"error_vs_truth_mm\": " +
                JsonNumber((nav.tips_in_ct.point(k) - truth->point(k)).norm());
    }
    points += "}";
  }
  field("navigation", points + "\n  ]", /*last=*/true);
  return out + "}\n";
}

}  // namespace ciscal
