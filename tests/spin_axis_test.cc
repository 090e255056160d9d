// Spin calibration: the shaft axis estimators, their
// refusals, and the tool-tip frame's convention.

#include "ciscal/solvers/spin/spin_axis.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <functional>

#include "ciscal/core/error.h"
#include "ciscal/sim/random.h"
#include "ciscal/sim/synthetic_spin.h"
#include "ciscal/solvers/spin/spin_axis_plus.h"
#include "ciscal/solvers/spin/tool_tip_frame.h"

namespace ciscal {
namespace {

using ::testing::HasSubstr;

SpinScenario NoiseFree() {
  SpinScenario s;
  s.wobble_deg = 0.0;
  s.orientation_noise_deg = 0.0;
  s.position_noise_mm = 0.0;
  return s;
}

// PLUS's computation as vtkIGSIOSpinCalibrationAlgo writes it, on 4x4
// matrices: the inverse of frame k times frame k-1, (Q - I)^T (Q - I)
// summed, the smallest eigenvalue's eigenvector (here from an SVD of A,
// whose last right singular vector it is).
Vec3 PlusAxisAsWritten(const std::vector<Rigid3>& poses, double* error) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  for (size_t k = 1; k < poses.size(); ++k) {
    const Eigen::Matrix4d inst =
        poses[k].matrix().inverse() * poses[k - 1].matrix();
    const Eigen::Matrix3d ri =
        inst.topLeftCorner<3, 3>() - Eigen::Matrix3d::Identity();
    a += ri.transpose() * ri;
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(a, Eigen::ComputeFullV);
  *error = std::sqrt(svd.singularValues()(2) / poses.size());
  return svd.matrixV().col(2);
}

TEST(SpinAxisTest, ClosedFormsRecoverTheAxisOnNoiseFreeData) {
  Rng rng(3);
  const SpinRecording recording = GenerateSpinRecording(NoiseFree(), &rng);
  const PlusSpinAxis plus = EstimateSpinAxisPlus(recording.poses);
  double written_error = 0.0;
  const Vec3 written = PlusAxisAsWritten(recording.poses, &written_error);
  // Same formula, to 1e-9 (either sign: an eigenvector's is arbitrary).
  EXPECT_LT((plus.axis - written).norm() * (plus.axis + written).norm(), 1e-9)
      << plus.axis.transpose() << " vs " << written.transpose();
  EXPECT_NEAR(plus.error, written_error, 1e-9);
  EXPECT_LT(AxisAngleDeg(plus.axis, recording.shaft_axis), 1e-7);
  EXPECT_LT(plus.error, 1e-7);

  const SpinAxisEstimate fixed = EstimateSpinAxis(recording.poses);
  EXPECT_LT(AxisAngleDeg(fixed.axis, recording.shaft_axis), 1e-7);
  EXPECT_LT(fixed.residual_rms_deg, 1e-6);
  // The generator's twist at the frame nearest the sweep's turning point.
  double range = 0.0;
  for (int k = 0; k < 200; ++k) {
    range = std::max(range, 90.0 * (1.0 - std::cos(2.0 * M_PI * k / 199.0)));
  }
  EXPECT_NEAR(fixed.motion.spin_range_deg, range, 1e-6);
  EXPECT_LT(fixed.motion.tilt_rms_deg, 1e-6);
}

TEST(SpinAxisTest, PlusClosedFormIsPlusFormulaOnNoisyData) {
  Rng rng(9);
  const SpinRecording recording = GenerateSpinRecording(SpinScenario(), &rng);
  const PlusSpinAxis plus = EstimateSpinAxisPlus(recording.poses);
  double written_error = 0.0;
  const Vec3 written = PlusAxisAsWritten(recording.poses, &written_error);
  EXPECT_LT((plus.axis - written).norm() * (plus.axis + written).norm(), 1e-9);
  EXPECT_NEAR(plus.error, written_error, 1e-12);
  EXPECT_GT(AxisAngleDeg(plus.axis, recording.shaft_axis), 1e-3);  // noisy
}

TEST(SpinAxisTest, SpinRangeIsUnwrappedPastAHalfTurn) {
  SpinScenario s = NoiseFree();
  s.spin_range_deg = 400.0;
  s.spin_sweeps = 1.0;
  Rng rng(4);
  const SpinRecording recording = GenerateSpinRecording(s, &rng);
  EXPECT_NEAR(
      MeasureSpinMotion(recording.poses, recording.shaft_axis).spin_range_deg,
      400.0, 1e-6);
}

TEST(SpinAxisTest, IndependentUncertaintyMatchesTheScatter) {
  // 95% coverage of the independent-frame region under independent errors
  // and the estimate's RMS error within 15% of the claimed sigma.
  SpinScenario s;
  s.wobble_correlation_frames = 0.0;
  int inside = 0;
  double error2 = 0.0, claimed2 = 0.0;
  constexpr int kTrials = 400;
  for (int i = 0; i < kTrials; ++i) {
    Rng rng = TrialRng(11, i);
    const SpinRecording recording = GenerateSpinRecording(s, &rng);
    const SpinAxisEstimate e = EstimateSpinAxis(recording.poses);
    inside +=
        AxisMahalanobisSquared(e.independent, e.axis, recording.shaft_axis) <=
        e.independent.quantile_95;
    const double error = AxisAngleDeg(e.axis, recording.shaft_axis);
    error2 += error * error;
    claimed2 += e.independent.sigma_deg * e.independent.sigma_deg;
  }
  const double coverage = static_cast<double>(inside) / kTrials;
  EXPECT_GE(coverage, 0.92);
  EXPECT_LE(coverage, 0.98);
  EXPECT_NEAR(std::sqrt(error2 / claimed2), 1.0, 0.15);
}

// Both estimators refuse `poses` with a message holding `message`.
void ExpectBothRefuse(const std::vector<Rigid3>& poses,
                      const std::string& message) {
  for (const auto& run :
       {std::function<void()>([&] { EstimateSpinAxis(poses); }),
        std::function<void()>([&] { EstimateSpinAxisPlus(poses); })}) {
    try {
      run();
      ADD_FAILURE() << "accepted; expected \"" << message << "\"";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(message));
    }
  }
}

TEST(SpinAxisTest, TooFewFramesAreRefused) {
  SpinScenario s = NoiseFree();
  s.num_frames = 9;
  Rng rng(5);
  ExpectBothRefuse(GenerateSpinRecording(s, &rng).poses,
                   "9 frames; expected at least 10");
}

TEST(SpinAxisTest, TooLittleSpinIsRefused) {
  SpinScenario s;
  s.spin_range_deg = 20.0;
  s.spin_sweeps = 1.0;
  Rng rng(6);
  ExpectBothRefuse(GenerateSpinRecording(s, &rng).poses,
                   "degrees about its shaft; expected at least 30");
}

TEST(SpinAxisTest, APivotRecordingIsRefused) {
  // The tool swept round a 30 degree cone about the post, as in a pivot
  // calibration, instead of twisting about its shaft.
  std::vector<Rigid3> tilted;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Matrix3d r =
        Eigen::AngleAxisd(0.5 * std::sin(0.1 * k), Vec3::UnitX())
            .toRotationMatrix() *
        Eigen::AngleAxisd(0.5 * std::cos(0.1 * k), Vec3::UnitY())
            .toRotationMatrix();
    tilted.push_back(MakeRigid(r, Vec3::Zero()));
  }
  try {
    EstimateSpinAxis(tilted);
    ADD_FAILURE() << "a pivot accepted as a spin";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("tilted"));
  }
}

TEST(SpinAxisTest, BadOptionsAreRefused) {
  SpinAxisOptions options;
  options.spin.min_spin_deg = -1.0;
  Rng rng(8);
  const SpinRecording recording = GenerateSpinRecording(NoiseFree(), &rng);
  EXPECT_THROW(EstimateSpinAxis(recording.poses, options), InputError);
}

// PLUS's construction of the tip frame: Arun's SVD registration of (shaft
// axis, orthogonal axis, origin) from the tip frame's (0,0,-1), (1,0,0), 0
// onto the tool frame's, then a 180 degree turn about the tip frame's
// secondary axis when -Z points away from the marker origin.
Eigen::Matrix3d PlusRotationAsWritten(const Vec3& eigenvector,
                                      const Vec3& tip) {
  const double threshold = std::cos(20.0 * M_PI / 180.0);
  const bool backup = std::abs(eigenvector.x()) > threshold;
  const Vec3 secondary = backup ? Vec3::UnitY() : Vec3::UnitX();
  const Vec3 orthogonal =
      (secondary - secondary.dot(eigenvector) * eigenvector).normalized();
  Eigen::Matrix3d tool_points, shaft_points;  // rows: axis, orthogonal, 0
  tool_points << eigenvector.transpose(), orthogonal.transpose(), 0, 0, 0;
  shaft_points << 0, 0, -1, 1, 0, 0, 0, 0, 0;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(
      shaft_points.transpose() * tool_points,
      Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d v = svd.matrixV();
  Eigen::Matrix3d r = v * svd.matrixU().transpose();
  if (r.determinant() < 0) {
    v.col(2) *= -1.0;
    r = v * svd.matrixU().transpose();
  }
  if ((r.transpose() * tip).dot(Vec3(0, 0, -1)) > 0) {
    r = r * Eigen::AngleAxisd(M_PI, secondary).toRotationMatrix();
  }
  return r;
}

TEST(ToolTipFrameTest, FollowsPlusConvention) {
  const Vec3 tip(3.0, -2.0, -150.0);
  for (const Vec3& axis : {Vec3(0.05, -0.03, 1.0).normalized(),
                           Vec3(-0.05, 0.03, -1.0).normalized(),
                           Vec3(0.3, 0.2, 0.9).normalized()}) {
    const Eigen::Matrix3d r = PlusToolTipRotation(axis, tip);
    EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
    // -Z along the shaft, from the tip toward the marker origin.
    const Vec3 minus_z = -r.col(2);
    EXPECT_NEAR(std::abs(minus_z.dot(axis)), 1.0, 1e-12);
    EXPECT_LT(minus_z.dot(tip), 0.0);
    // X: the tool's X across the shaft.
    EXPECT_NEAR(r.col(0).dot(minus_z), 0.0, 1e-12);
    EXPECT_GT(r.col(0).x(), 0.0);
    EXPECT_NEAR(r.col(0).y() * minus_z.z() - r.col(0).z() * minus_z.y(),
                r.col(0).cross(minus_z).x(), 1e-12);
    // As PLUS builds it, whichever sign its eigenvector had.
    EXPECT_LT((r - PlusRotationAsWritten(axis, tip)).norm(), 1e-9);
    EXPECT_LT((r - PlusRotationAsWritten(-axis, tip)).norm(), 1e-9);
  }
}

TEST(ToolTipFrameTest, ShaftAlongToolXUsesToolY) {
  const Vec3 tip(-150.0, 2.0, 1.0);
  const Vec3 axis = Vec3(1.0, 0.1, 0.05).normalized();
  const Eigen::Matrix3d r = PlusToolTipRotation(axis, tip);
  EXPECT_NEAR(r.col(0).dot(axis), 0.0, 1e-12);
  EXPECT_GT(r.col(0).y(), 0.9);  // the tool's Y, made orthogonal
  // PLUS agrees when its eigenvector already points toward the markers;
  // with the other sign its flip negates X (header).
  EXPECT_LT((r - PlusRotationAsWritten(axis, tip)).norm(), 1e-9);
  const Eigen::Matrix3d flipped = PlusRotationAsWritten(-axis, tip);
  EXPECT_LT((r.col(2) - flipped.col(2)).norm(), 1e-9);
  EXPECT_LT((r.col(0) + flipped.col(0)).norm(), 1e-9);
}

TEST(ToolTipFrameTest, TipBesideTheMarkerOriginIsRefused) {
  try {
    PlusToolTipRotation(Vec3::UnitZ(), Vec3(80.0, 0.0, 0.5));
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("which way the shaft points"));
  }
}

}  // namespace
}  // namespace ciscal
