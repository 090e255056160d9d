#include "apps/pa2_compare.h"

#include <chrono>
#include <cstdio>

#include "apps/course_report.h"
#include "apps/pa2_report.h"
#include "ciscal/core/error.h"
#include "ciscal/core/json_util.h"
#include "ciscal/core/string_util.h"

namespace ciscal {

std::vector<Pa2Variant> Pa2Variants(
    const Pa2Options& base, const std::vector<const PivotMethodInfo*>& methods,
    const std::vector<LossType>& losses) {
  std::vector<Pa2Variant> variants;
  Pa2Options course = base;
  course.pivot_method = "algebraic";
  course.distortion->max_degree = 5;
  course.distortion->directions = {DistortionDirection::kCorrection};
  course.min_pivot_frames_inside = 1000000;  // every frame
  variants.push_back({"course recipe (correction<=5, algebraic)", course});
  for (const PivotMethodInfo* method : methods) {
    for (size_t i = 0; i < (method->takes_loss ? losses.size() : 1); ++i) {
      Pa2Options options = base;
      options.pivot_method = method->id;
      if (method->takes_loss) options.calibration.refine.loss.type = losses[i];
      variants.push_back(
          {PivotMethodRowName(*method, options.calibration), options});
    }
  }
  return variants;
}

void ComparePa2(const std::string& root,
                const std::vector<Pa2Variant>& variants) {
  const Pa2Input input = ReadPa2Input(root);
  const Pa2References references = ReadPa2References(input, root);
  const std::optional<PointCloud> truth =
      references.truth
          ? std::optional<PointCloud>(TrueTipsInCt(*references.truth))
          : std::nullopt;
  std::printf("\nPA2 %s (%zu navigation frames)\n", root.c_str(),
              input.em_nav.size());
  std::printf("%-42s %-24s %8s %9s %9s %9s %9s %8s\n", "variant",
              "distortion model", "FRE", "vs out2", "RMS", "vs truth", "RMS",
              "time ms");
  for (const Pa2Variant& variant : variants) {
    const auto start = std::chrono::steady_clock::now();
    Pa2Result result;
    try {
      result = RunPa2(input, variant.options);
    } catch (const InputError& error) {
      std::printf("%-42s refused: %s\n", variant.name.c_str(), error.what());
      continue;
    }
    const double ms = std::chrono::duration<double, std::milli>(
                          std::chrono::steady_clock::now() - start)
                          .count();
    const PointCloud& tips = result.navigation.tips_in_ct;
    std::string row =
        StringPrintf("%-42s %-24s %8.4f", variant.name.c_str(),
                     DistortionModelName(result.distortion).c_str(),
                     result.navigation.fre_rms_mm);
    const std::optional<PointCloud>& output2 = references.output2;
    for (const std::optional<PointCloud>* reference : {&output2, &truth}) {
      if (*reference) {
        const PointErrors e =
            ComparePoints(tips.points(), (*reference)->points());
        row += StringPrintf(" %9.4f %9.4f", e.max, e.rms);
      } else {
        row += StringPrintf(" %9s %9s", "-", "-");
      }
    }
    std::printf("%s %8.1f\n", row.c_str(), ms);
  }
  if (truth && references.output2) {
    const PointErrors e =
        ComparePoints(references.output2->points(), truth->points());
    std::printf("%-42s %-24s %8s %9s %9s %9.4f %9.4f\n", "the course's output2",
                "", "", "", "", e.max, e.rms);
  }
}

}  // namespace ciscal
