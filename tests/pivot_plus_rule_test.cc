#include "ciscal/solvers/estimators/pivot_plus_rule.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>

#include "ciscal/sim/synthetic.h"
#include "ciscal/solvers/methods/pivot_methods.h"
#include "ciscal/solvers/pivot/pivot_algebraic.h"
#include "ciscal/solvers/pivot/probe_poses.h"

namespace ciscal {
namespace {

// The rule written out independently: rows as (a, b) pairs, solved by the
// normal equations instead of an SVD, the sigma test on a row list.
struct Row {
  Eigen::Matrix<double, 1, 6> a;
  double b;
  int frame;
};

Eigen::Matrix<double, 6, 1> NormalSolve(const std::vector<Row>& rows) {
  Eigen::Matrix<double, 6, 6> ata = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> atb = Eigen::Matrix<double, 6, 1>::Zero();
  for (const Row& row : rows) {
    ata += row.a.transpose() * row.a;
    atb += row.a.transpose() * row.b;
  }
  return ata.ldlt().solve(atb);
}

std::vector<int> IndependentRule(const std::vector<Rigid3>& poses,
                                 Eigen::Matrix<double, 6, 1>* x) {
  std::vector<Row> rows;
  for (size_t k = 0; k < poses.size(); ++k) {
    for (int axis = 0; axis < 3; ++axis) {
      Row row;
      row.a.head<3>() = poses[k].linear().row(axis);
      row.a.tail<3>() = -Eigen::RowVector3d::Unit(axis);
      row.b = -poses[k].translation()[axis];
      row.frame = static_cast<int>(k);
      rows.push_back(row);
    }
  }
  std::vector<bool> out(poses.size(), false);
  for (;;) {
    *x = NormalSolve(rows);
    std::vector<double> r;
    for (const Row& row : rows) r.push_back(row.a.dot(*x) - row.b);
    double mean = 0.0;
    for (double v : r) mean += v / r.size();
    double var = 0.0;
    for (double v : r) var += (v - mean) * (v - mean) / r.size();
    const double sigma = std::sqrt(var);
    std::vector<Row> kept;
    for (size_t i = 0; i < rows.size(); ++i) {
      if (sigma > 1e-9 && std::abs(r[i] - mean) >= 3.0 * sigma) {
        out[rows[i].frame] = true;
      } else {
        kept.push_back(rows[i]);
      }
    }
    if (kept.size() == rows.size()) break;
    rows = kept;
  }
  std::vector<int> frames;
  for (size_t k = 0; k < out.size(); ++k) {
    if (out[k]) frames.push_back(static_cast<int>(k));
  }
  return frames;
}

SyntheticPivot Slipped(uint64_t seed, double sigma_mm, double fraction) {
  Rng rng(seed);
  PivotScenario scenario;
  scenario.num_frames = 20;
  scenario.noise_sigma_mm = sigma_mm;
  scenario.outlier_fraction = fraction;
  return GeneratePivotRecording(scenario, &rng);
}

TEST(PivotPlusRule, DropsTheSlippedFramesAsAnIndependentComputationDoes) {
  int found = 0;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE(seed);
    const SyntheticPivot rec = Slipped(seed, 0.1, 0.2);
    ASSERT_FALSE(rec.outlier_frames.empty());
    const std::vector<Rigid3> poses =
        EstimateProbePoses(rec.frames, RegistrationMethod::kHorn).poses;
    const PlusRuleResult plus = SolvePivotPlusRule(poses);
    Eigen::Matrix<double, 6, 1> x;
    EXPECT_EQ(plus.dropped_frames, IndependentRule(poses, &x));
    EXPECT_LT((plus.pivot.tip - x.head<3>()).norm(), 1e-6);
    EXPECT_LT((plus.pivot.post - x.tail<3>()).norm(), 1e-6);
    EXPECT_GT(plus.dropped_rows, 0);
    // Every slipped frame is out; with 0.1 mm noise a slip of 5-20 mm is
    // far outside 3 sigma once the other slips are gone.
    for (int frame : rec.outlier_frames) {
      EXPECT_THAT(plus.dropped_frames, testing::Contains(frame));
    }
    found += plus.dropped_frames == rec.outlier_frames;
    // Least squares on every row is pulled off the post by the slips.
    const PivotResult all = SolvePivotAlgebraic(poses);
    EXPECT_LT((plus.pivot.post - rec.post).norm(),
              (all.post - rec.post).norm());
  }
  std::printf("PLUS's rule dropped exactly the slipped frames in %d of 10\n",
              found);
}

TEST(PivotPlusRule, DropsNothingWithoutOutliers) {
  const SyntheticPivot exact = Slipped(3, 0.0, 0.0);
  const PlusRuleResult plus = SolvePivotPlusRule(exact.poses);
  EXPECT_EQ(plus.dropped_rows, 0);
  EXPECT_TRUE(plus.dropped_frames.empty());
  EXPECT_LT((plus.pivot.post - exact.post).norm(), 1e-9);
  EXPECT_LT((plus.pivot.tip - exact.tip).norm(), 1e-9);
}

TEST(PivotPlusRule, RegistryEntryReportsDroppedFramesAndACovariance) {
  const SyntheticPivot rec = Slipped(4, 0.1, 0.2);
  const PivotEstimate estimate =
      EstimatePivot(FindPivotMethod("plus_rule"), rec.frames);
  const PlusRuleResult plus = SolvePivotPlusRule(
      EstimateProbePoses(rec.frames, RegistrationMethod::kHorn).poses);
  EXPECT_EQ(estimate.rejected_frames, plus.dropped_frames);
  EXPECT_EQ(estimate.pivot.post, plus.pivot.post);
  ASSERT_TRUE(estimate.post.valid);
  // The noise of F_k tip - post from 0.1 mm marker noise: a few tenths.
  EXPECT_GT(estimate.noise_sigma_mm, 0.01);
  EXPECT_LT(estimate.noise_sigma_mm, 1.0);
  EXPECT_LT(MahalanobisSquared(estimate.post, estimate.pivot.post - rec.post),
            3.0 * kChiSquare3Dof95);
}

}  // namespace
}  // namespace ciscal
