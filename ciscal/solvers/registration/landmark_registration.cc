#include "ciscal/solvers/registration/landmark_registration.h"

#include <cmath>
#include <map>

#include "ciscal/core/error.h"
#include "ciscal/solvers/registration/registration_error_theory.h"
#include "ciscal/solvers/registration/registration_input.h"
#include "ciscal/solvers/registration/registration_tre.h"

namespace ciscal {
namespace {

void PairLandmarks(const PointList& moving, const PointList& fixed,
                   LandmarkRegistration* result) {
  result->by_label = !moving.labels.empty() && !fixed.labels.empty();
  if (!result->by_label) {
    if (moving.points.size() != fixed.points.size()) {
      throw InputError(
          "pairing by order (" +
          std::string(moving.labels.empty() ? moving.source : fixed.source) +
          " has no labels): the moving list has " +
          std::to_string(moving.points.size()) + " points and the fixed " +
          std::to_string(fixed.points.size()) +
          "; expected equal counts, or labels in both");
    }
    for (int i = 0; i < moving.points.size(); ++i) {
      result->pairs.push_back({i, i, ""});
    }
    return;
  }
  std::map<std::string, int> fixed_index;
  for (size_t j = 0; j < fixed.labels.size(); ++j) {
    fixed_index[fixed.labels[j]] = static_cast<int>(j);
  }
  std::map<std::string, bool> paired;
  for (size_t i = 0; i < moving.labels.size(); ++i) {
    const auto it = fixed_index.find(moving.labels[i]);
    if (it == fixed_index.end()) {
      result->unpaired_moving.push_back(moving.labels[i]);
      continue;
    }
    result->pairs.push_back({static_cast<int>(i), it->second, it->first});
    paired[it->first] = true;
  }
  for (const std::string& label : fixed.labels) {
    if (!paired.count(label)) result->unpaired_fixed.push_back(label);
  }
  if (result->pairs.empty()) {
    throw InputError("pairing by label: no label of " + moving.source +
                     " is in " + fixed.source +
                     "; expected the same landmark names in both");
  }
}

std::vector<Eigen::Matrix3d> PairCovariances(
    const PointCovariances& covariances,
    const std::vector<LandmarkPair>& pairs) {
  std::vector<Eigen::Matrix3d> result;
  if (covariances.labels.empty()) {
    if (covariances.covariances.size() != pairs.size()) {
      throw InputError(covariances.source + ": " +
                       std::to_string(covariances.covariances.size()) +
                       " covariances for " + std::to_string(pairs.size()) +
                       " pairs; expected one a pair, in the pairs' order (or "
                       "labelled)");
    }
    return covariances.covariances;
  }
  std::map<std::string, int> index;
  for (size_t k = 0; k < covariances.labels.size(); ++k) {
    index[covariances.labels[k]] = static_cast<int>(k);
  }
  for (const LandmarkPair& pair : pairs) {
    const auto it = index.find(pair.label);
    if (pair.label.empty() || it == index.end()) {
      throw InputError(covariances.source + ": no covariance for pair " +
                       (pair.label.empty()
                            ? std::to_string(&pair - &pairs[0] + 1)
                            : "\"" + pair.label + "\"") +
                       "; labelled covariances need labelled point lists "
                       "with every pair's label");
    }
    result.push_back(covariances.covariances[it->second]);
  }
  return result;
}

}  // namespace

LandmarkRegistration RegisterLandmarks(
    const PointList& moving, const PointList& fixed,
    const PointCovariances* covariances, const PointList* targets,
    const LandmarkRegistrationOptions& options) {
  options.registration.Validate();
  if (!(std::isfinite(options.fle_rms_mm) && options.fle_rms_mm >= 0.0)) {
    throw InputError("the FLE must be a number of mm >= 0 (0 estimates it)");
  }
  LandmarkRegistration result;
  PairLandmarks(moving, fixed, &result);
  std::vector<int> moving_index, fixed_index;
  for (const LandmarkPair& pair : result.pairs) {
    moving_index.push_back(pair.moving);
    fixed_index.push_back(pair.fixed);
  }
  const PointCloud m = SelectPoints(moving.points, moving_index);
  const PointCloud f = SelectPoints(fixed.points, fixed_index);
  PointRegistrationOptions registration = options.registration;
  if (covariances != nullptr) {
    registration.covariances = PairCovariances(*covariances, result.pairs);
  }
  result.weighted = registration.refine && !registration.covariances.empty();
  const std::string context =
      "registration of " + std::to_string(result.pairs.size()) + " pairs";
  WithContext(context, [&] {
    CheckRegistrationInput(m, f);  // before the outlier rule fits subsets
    return 0;
  });
  if (options.exclude_outliers) {
    result.exclusion =
        ExcludeLeaveOneOutOutliers(m, f, registration, options.outlier_rule);
  } else {
    for (int i = 0; i < m.size(); ++i) result.exclusion.kept.push_back(i);
  }
  const std::vector<int>& kept = result.exclusion.kept;
  const PointCloud km = SelectPoints(m, kept);
  const PointCloud kf = SelectPoints(f, kept);
  const PointRegistrationOptions kept_options = SelectPairs(registration, kept);
  result.fit = WithContext(
      context, [&] { return RegisterPointPairs(km, kf, kept_options); });
  result.leave_one_out_mm = LeaveOneOutResiduals(km, kf, kept_options);

  const int n = km.size();
  result.fle_estimated = options.fle_rms_mm == 0.0;
  result.fle_rms_mm = result.fle_estimated
                          ? result.fit.fre_rms_mm / std::sqrt(1.0 - 2.0 / n)
                          : options.fle_rms_mm;
  result.predicted_fre_rms_mm = PredictedFreRms(n, result.fle_rms_mm);
  if (targets == nullptr) return result;
  const PointCloud mapped = km.Transformed(result.fit.moving_to_fixed);
  for (int t = 0; t < targets->points.size(); ++t) {
    TargetPrediction target;
    if (!targets->labels.empty()) target.label = targets->labels[t];
    target.fixed_mm =
        options.targets_in_moving
            ? Vec3(result.fit.moving_to_fixed * targets->points.point(t))
            : targets->points.point(t);
    target.tre_rms_mm =
        PredictedTreRms(mapped, target.fixed_mm, result.fle_rms_mm);
    if (!kept_options.covariances.empty()) {
      std::vector<Eigen::Matrix3d> weights;
      if (kept_options.refine) {
        for (const Eigen::Matrix3d& c : kept_options.covariances) {
          weights.push_back(c.inverse());
        }
      }
      const Eigen::Matrix3d covariance = PredictTreCovariances(
          mapped, kept_options.covariances, weights,
          PointCloud(Eigen::Matrix3Xd(target.fixed_mm)))[0];
      target.covariance_mm2 = covariance;
      target.tre_rms_anisotropic_mm = std::sqrt(covariance.trace());
    }
    result.targets.push_back(target);
  }
  return result;
}

}  // namespace ciscal
