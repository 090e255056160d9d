// register_app's pipeline (ciscal/solvers/registration/landmark_registration.h)
// and its parts: the fit against Horn and SVD, FRE and leave-one-out residuals
// against an independent computation here, the TRE predictions against seeded
// simulations, the outlier rule, pairing and refusals.

#include "ciscal/solvers/registration/landmark_registration.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "ciscal/core/error.h"
#include "ciscal/sim/synthetic_landmarks.h"
#include "ciscal/solvers/registration/horn_registration.h"
#include "ciscal/solvers/registration/registration_error_theory.h"
#include "ciscal/solvers/registration/registration_tre.h"
#include "ciscal/solvers/registration/svd_registration.h"

namespace ciscal {
namespace {

using testing::HasSubstr;

// Least squares by Kabsch's construction, written out here so that the
// pipeline is checked against code it does not share.
Rigid3 Kabsch(const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& b) {
  const Vec3 ca = a.rowwise().mean(), cb = b.rowwise().mean();
  const Eigen::Matrix3d h = (a.colwise() - ca) * (b.colwise() - cb).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(
      h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant();
  const Eigen::Matrix3d r = svd.matrixV() * d * svd.matrixU().transpose();
  Rigid3 t = Rigid3::Identity();
  t.linear() = r;
  t.translation() = cb - r * ca;
  return t;
}

PointList List(const PointCloud& points, std::vector<std::string> labels = {}) {
  PointList list;
  list.source = "test";
  list.points = points;
  list.labels = std::move(labels);
  return list;
}

LandmarkProblem Problem(uint64_t seed, LandmarkScenario scenario = {}) {
  Rng rng(seed);
  return GenerateLandmarkProblem(scenario, &rng);
}

double MaxAbs(const Eigen::Matrix4d& a, const Eigen::Matrix4d& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

TEST(LandmarkRegistration, NoiseFreeReproducesHornAndSvdTo1e9) {
  LandmarkScenario scenario;
  scenario.model_sigma_mm = Vec3::Zero();
  scenario.digitizer_sigma_mm = 0.0;
  const LandmarkProblem p = Problem(1, scenario);
  for (RegistrationMethod method :
       {RegistrationMethod::kHorn, RegistrationMethod::kSvd}) {
    for (bool refine : {false, true}) {
      LandmarkRegistrationOptions options;
      options.registration.method = method;
      options.registration.refine = refine;
      const LandmarkRegistration r = RegisterLandmarks(
          List(p.moving), List(p.fixed), nullptr, nullptr, options);
      const Rigid3 closed = method == RegistrationMethod::kHorn
                                ? RegisterHorn(p.moving, p.fixed)
                                : RegisterSvd(p.moving, p.fixed);
      EXPECT_LT(MaxAbs(r.fit.moving_to_fixed.matrix(), closed.matrix()), 1e-9);
      EXPECT_LT(
          MaxAbs(r.fit.moving_to_fixed.matrix(), p.moving_to_fixed.matrix()),
          1e-9);
      EXPECT_LT(r.fit.fre_rms_mm, 1e-9);
    }
  }
}

TEST(LandmarkRegistration, ResidualsAndLeaveOneOutMatchAnIndependentFit) {
  const LandmarkProblem p = Problem(2);
  LandmarkRegistrationOptions options;
  const LandmarkRegistration r =
      RegisterLandmarks(List(p.moving, p.labels), List(p.fixed, p.labels),
                        nullptr, nullptr, options);
  const int n = p.moving.size();
  const Rigid3 fit = Kabsch(p.moving.points(), p.fixed.points());
  double sum = 0.0;
  ASSERT_EQ(r.fit.residuals_mm.size(), static_cast<size_t>(n));
  ASSERT_EQ(r.leave_one_out_mm.size(), static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double residual = (fit * p.moving.point(i) - p.fixed.point(i)).norm();
    sum += residual * residual;
    EXPECT_NEAR(r.fit.residuals_mm[i], residual, 1e-9);
    Eigen::Matrix3Xd a(3, n - 1), b(3, n - 1);
    for (int j = 0, k = 0; j < n; ++j) {
      if (j == i) continue;
      a.col(k) = p.moving.point(j);
      b.col(k++) = p.fixed.point(j);
    }
    const Rigid3 without = Kabsch(a, b);
    ASSERT_TRUE(r.leave_one_out_mm[i].has_value());
    EXPECT_NEAR(*r.leave_one_out_mm[i],
                (without * p.moving.point(i) - p.fixed.point(i)).norm(), 1e-9);
    // A point left out fits worse than when it is in the fit.
    EXPECT_GT(*r.leave_one_out_mm[i], r.fit.residuals_mm[i]);
  }
  EXPECT_NEAR(r.fit.fre_rms_mm, std::sqrt(sum / n), 1e-12);
  EXPECT_TRUE(r.by_label);
  EXPECT_TRUE(r.fle_estimated);
  EXPECT_NEAR(r.fle_rms_mm, r.fit.fre_rms_mm / std::sqrt(1.0 - 2.0 / n), 1e-12);
}

TEST(LandmarkRegistration, LeaveOneOutIsUnavailableWhenTheOthersAreTooFew) {
  const LandmarkProblem p = Problem(3);
  const PointCloud m(p.moving.points().leftCols(3));
  const PointCloud f(p.fixed.points().leftCols(3));
  const LandmarkRegistration r =
      RegisterLandmarks(List(m), List(f), nullptr, nullptr, {});
  for (const auto& loo : r.leave_one_out_mm) EXPECT_FALSE(loo.has_value());
}

// The isotropic prediction is the anisotropic one with Sigma = sigma^2 I.
TEST(RegistrationTre, IsotropicCaseIsFitzpatrickWestMaurer) {
  const LandmarkProblem p = Problem(4);
  const double sigma = 0.7;
  const std::vector<Eigen::Matrix3d> covariances(
      p.fixed.size(), sigma * sigma * Eigen::Matrix3d::Identity());
  const std::vector<Eigen::Matrix3d> tre =
      PredictTreCovariances(p.fixed, covariances, {}, p.targets);
  for (int t = 0; t < p.targets.size(); ++t) {
    const double fwm =
        PredictedTreRms(p.fixed, p.targets.point(t), std::sqrt(3.0) * sigma);
    EXPECT_NEAR(std::sqrt(tre[t].trace()), fwm, 1e-9 * fwm);
  }
  // Weighted with W = Sigma^-1 the same (equal weights change nothing).
  const std::vector<Eigen::Matrix3d> weights(
      p.fixed.size(), Eigen::Matrix3d::Identity() / (sigma * sigma));
  const std::vector<Eigen::Matrix3d> weighted =
      PredictTreCovariances(p.fixed, covariances, weights, p.targets);
  EXPECT_LT((weighted[0] - tre[0]).cwiseAbs().maxCoeff(), 1e-12);
}

struct SimulationCase {
  const char* name;
  bool anisotropic;
  bool weighted;  // refined with the covariances
};

class TreSimulation : public testing::TestWithParam<SimulationCase> {};

// Seeded Monte Carlo: the RMS of the actual target error over many noise
// draws against the prediction, within 10%; the prediction from the known
// FLE (isotropic: FWM 1998 with --fle_mm; anisotropic: Danilchenko &
// Fitzpatrick from the covariances).
TEST_P(TreSimulation, PredictionWithinTenPercent) {
  const SimulationCase c = GetParam();
  constexpr uint64_t kSeed = 1313;
  constexpr int kTrials = 3000;
  LandmarkScenario scenario;
  // Isotropic; or an image with 2 mm slices and sharp in-plane, which the
  // isotropic formula (same RMS FLE) mispredicts.
  scenario.model_sigma_mm =
      c.anisotropic ? Vec3(0.1, 0.1, 1.5) : Vec3::Constant(0.5);
  scenario.digitizer_sigma_mm = c.anisotropic ? 0.1 : 0.0;
  LandmarkProblem p = Problem(kSeed, scenario);
  PointCovariances covariances;
  covariances.source = "simulation";
  covariances.covariances = p.covariances;
  LandmarkRegistrationOptions options;
  options.registration.refine = c.weighted;
  const double fle_rms = std::sqrt(p.covariances[0].trace());
  options.fle_rms_mm = fle_rms;
  const PointList targets = List(p.targets, p.target_labels);
  const LandmarkRegistration prediction = RegisterLandmarks(
      List(p.moving), List(p.fixed), c.anisotropic ? &covariances : nullptr,
      &targets, options);
  std::vector<double> sum_squares(p.targets.size(), 0.0);
  std::vector<Vec3> axis_squares(p.targets.size(), Vec3::Zero());
  for (int trial = 0; trial < kTrials; ++trial) {
    Rng rng = TrialRng(kSeed, trial);
    DrawLandmarkNoise(scenario, &p, &rng);
    PointRegistrationOptions fit_options = options.registration;
    if (c.anisotropic) fit_options.covariances = p.covariances;
    const Rigid3 fit =
        RegisterPointPairs(p.moving, p.fixed, fit_options).moving_to_fixed;
    for (int t = 0; t < p.targets.size(); ++t) {
      // The target's true position in the tracker, mapped by the fit.
      const Vec3 in_tracker = p.moving_to_fixed.inverse() * p.targets.point(t);
      const Vec3 error = fit * in_tracker - p.targets.point(t);
      sum_squares[t] += error.squaredNorm();
      axis_squares[t] += error.cwiseAbs2();
    }
  }
  for (int t = 0; t < p.targets.size(); ++t) {
    const double simulated = std::sqrt(sum_squares[t] / kTrials);
    const TargetPrediction& target = prediction.targets[t];
    const double predicted =
        c.anisotropic ? target.tre_rms_anisotropic_mm : target.tre_rms_mm;
    std::printf(
        "%s target %d: predicted TRE RMS %.4f mm, simulated %.4f mm "
        "(seed %llu, %d trials; isotropic formula %.4f mm)\n",
        c.name, t + 1, predicted, simulated,
        static_cast<unsigned long long>(kSeed), kTrials, target.tre_rms_mm);
    EXPECT_NEAR(predicted, simulated, 0.10 * simulated);
    if (!c.anisotropic) continue;
    // Per axis too, where an isotropic model cannot say anything: the
    // error is mostly along the slice direction.
    const Vec3 axis_simulated = (axis_squares[t] / kTrials).cwiseSqrt();
    const Vec3 axis_predicted = target.covariance_mm2->diagonal().cwiseSqrt();
    std::printf(
        "  per axis: predicted %.4f %.4f %.4f, simulated %.4f %.4f "
        "%.4f mm\n",
        axis_predicted.x(), axis_predicted.y(), axis_predicted.z(),
        axis_simulated.x(), axis_simulated.y(), axis_simulated.z());
    // The slice axis within 10%; the in-plane axes, ten times smaller and
    // sensitive to the fiducials the first-order model is evaluated at
    // (the measured ones, 1.5 mm off), within 15% (they were 9% off at
    // 1.5 mm, 1-2% with all sigmas divided by 10).
    EXPECT_NEAR(axis_predicted.z(), axis_simulated.z(),
                0.10 * axis_simulated.z());
    for (int k = 0; k < 2; ++k) {
      EXPECT_NEAR(axis_predicted[k], axis_simulated[k],
                  0.15 * axis_simulated[k]);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, TreSimulation,
    testing::Values(SimulationCase{"isotropic_horn", false, false},
                    SimulationCase{"anisotropic_horn", true, false},
                    SimulationCase{"anisotropic_weighted", true, true}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(LandmarkRegistration, OutlierRuleExcludesTheSlippedLandmarkOnly) {
  LandmarkScenario scenario;
  scenario.num_landmarks = 10;
  scenario.slip_landmark = 6;
  scenario.slip_mm = 10.0;
  const LandmarkProblem p = Problem(5, scenario);
  LandmarkRegistrationOptions options;
  options.exclude_outliers = true;
  const LandmarkRegistration r =
      RegisterLandmarks(List(p.moving, p.labels), List(p.fixed, p.labels),
                        nullptr, nullptr, options);
  ASSERT_EQ(r.exclusion.excluded, std::vector<int>{6});
  EXPECT_GT(r.exclusion.excluded_ratio[0], options.outlier_rule.factor);
  EXPECT_EQ(r.exclusion.kept.size(), 9u);
  EXPECT_EQ(r.fit.residuals_mm.size(), 9u);
  // Without the slip, nothing is excluded.
  scenario.slip_landmark = -1;
  const LandmarkProblem clean = Problem(5, scenario);
  const LandmarkRegistration none = RegisterLandmarks(
      List(clean.moving), List(clean.fixed), nullptr, nullptr, options);
  EXPECT_TRUE(none.exclusion.excluded.empty());
}

// The rule's error rates over seeded problems (the default scenario: FLE
// 0.39, 0.39, 1.03 mm per axis, 10 landmarks): clean problems rarely lose a
// landmark (at most 1% of them), a 6 mm slip is found (80%), mostly alone.
TEST(LandmarkRegistration, OutlierRuleRates) {
  constexpr uint64_t kSeed = 2013;
  constexpr int kTrials = 200;
  LandmarkScenario scenario;
  scenario.num_landmarks = 10;
  LandmarkRegistrationOptions options;
  options.exclude_outliers = true;
  int false_exclusions = 0, found = 0, found_alone = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    Rng rng = TrialRng(kSeed, trial);
    scenario.slip_landmark = -1;
    const LandmarkProblem clean = GenerateLandmarkProblem(scenario, &rng);
    false_exclusions += RegisterLandmarks(List(clean.moving), List(clean.fixed),
                                          nullptr, nullptr, options)
                            .exclusion.excluded.size();
    scenario.slip_landmark = trial % 10;
    scenario.slip_mm = 6.0;
    const LandmarkProblem slipped = GenerateLandmarkProblem(scenario, &rng);
    const std::vector<int> excluded =
        RegisterLandmarks(List(slipped.moving), List(slipped.fixed), nullptr,
                          nullptr, options)
            .exclusion.excluded;
    const bool hit = std::count(excluded.begin(), excluded.end(),
                                scenario.slip_landmark) == 1;
    found += hit;
    found_alone += hit && excluded.size() == 1;
  }
  std::printf(
      "seed %llu, %d problems: %d landmarks excluded from clean "
      "problems; 6 mm slip found in %d, alone in %d\n",
      static_cast<unsigned long long>(kSeed), kTrials, false_exclusions, found,
      found_alone);
  // Seen: 10 of the 2000 clean landmarks (0.5%; the anisotropic FLE
  // widens the spread the rule's 1e-4 assumes), 179 and 159 of 200.
  EXPECT_LE(false_exclusions, kTrials * 10 / 100);
  EXPECT_GE(found, kTrials * 8 / 10);
  EXPECT_GE(found_alone, kTrials * 7 / 10);
}

TEST(LandmarkRegistration, PairsByLabelInTheMovingOrder) {
  const LandmarkProblem p = Problem(6);
  std::vector<std::string> moving_labels = p.labels;
  moving_labels[0] = "extra";
  // The fixed list reversed: pairing by label must undo it.
  Eigen::Matrix3Xd reversed = p.fixed.points().rowwise().reverse();
  std::vector<std::string> fixed_labels(p.labels.rbegin(), p.labels.rend());
  const LandmarkRegistration r = RegisterLandmarks(
      List(p.moving, moving_labels), List(PointCloud(reversed), fixed_labels),
      nullptr, nullptr, {});
  ASSERT_EQ(r.pairs.size(), p.labels.size() - 1);
  EXPECT_EQ(r.pairs[0].label, "F-2");
  EXPECT_EQ(r.pairs[0].moving, 1);
  EXPECT_EQ(r.pairs[0].fixed, static_cast<int>(p.labels.size()) - 2);
  EXPECT_EQ(r.unpaired_moving, std::vector<std::string>{"extra"});
  EXPECT_EQ(r.unpaired_fixed, std::vector<std::string>{"F-1"});
  EXPECT_LT(r.fit.fre_rms_mm, 3.0);
}

std::string Refusal(const PointList& moving, const PointList& fixed,
                    const PointCovariances* covariances = nullptr) {
  try {
    RegisterLandmarks(moving, fixed, covariances, nullptr, {});
  } catch (const InputError& error) {
    return error.what();
  }
  return "accepted";
}

TEST(LandmarkRegistration, RefusesWhatCannotBeRegistered) {
  const LandmarkProblem p = Problem(7);
  EXPECT_THAT(
      Refusal(List(p.moving), List(PointCloud(p.fixed.points().leftCols(5)))),
      HasSubstr("the moving list has 8 points and the fixed 5"));
  EXPECT_THAT(Refusal(List(PointCloud(p.moving.points().leftCols(2))),
                      List(PointCloud(p.fixed.points().leftCols(2)))),
              HasSubstr("registration of 2 pairs: registration needs at "
                        "least 3 points, got 2"));
  Eigen::Matrix3Xd line(3, 4);
  line << 0, 1, 2, 3, 0, 2, 4, 6, 0, 3, 6, 9;
  EXPECT_THAT(Refusal(List(PointCloud(line)), List(PointCloud(line))),
              HasSubstr("collinear"));
  std::vector<std::string> other = p.labels;
  for (std::string& l : other) l += "x";
  EXPECT_THAT(Refusal(List(p.moving, p.labels), List(p.fixed, other)),
              HasSubstr("pairing by label: no label of"));
  PointCovariances short_list;
  short_list.source = "c.csv";
  short_list.covariances.assign(3, Eigen::Matrix3d::Identity());
  EXPECT_THAT(Refusal(List(p.moving), List(p.fixed), &short_list),
              HasSubstr("c.csv: 3 covariances for 8 pairs"));
}

}  // namespace
}  // namespace ciscal
