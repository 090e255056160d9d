#ifndef CISCAL_TESTS_JACOBIAN_CHECK_H_
#define CISCAL_TESTS_JACOBIAN_CHECK_H_

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace ciscal {

// Compares a cost function's Jacobians (in the manifolds' tangent spaces)
// with numeric differences, block by block, relative to the block's size:
// entry-wise relative errors (GradientChecker's own verdict) fail on entries
// that are exactly zero analytically and 1e-12 numerically.
inline testing::AssertionResult JacobiansMatchNumeric(
    const ceres::CostFunction& cost,
    const std::vector<const ceres::Manifold*>& manifolds,
    const std::vector<const double*>& parameters, double tolerance) {
  const ceres::NumericDiffOptions numeric;
  const ceres::GradientChecker checker(&cost, &manifolds, numeric);
  ceres::GradientChecker::ProbeResults results;
  checker.Probe(parameters.data(), tolerance, &results);
  if (!results.return_value) {
    return testing::AssertionFailure() << "the cost function failed";
  }
  for (size_t b = 0; b < parameters.size(); ++b) {
    const ceres::Matrix& autodiff = results.local_jacobians[b];
    const ceres::Matrix& numeric_jacobian = results.local_numeric_jacobians[b];
    const double error = (autodiff - numeric_jacobian).norm();
    if (error > tolerance * std::max(1.0, numeric_jacobian.norm())) {
      return testing::AssertionFailure()
             << "block " << b << ": |autodiff - numeric| = " << error
             << "\nautodiff:\n"
             << autodiff << "\nnumeric:\n"
             << numeric_jacobian;
    }
  }
  return testing::AssertionSuccess();
}

}  // namespace ciscal

#endif  // CISCAL_TESTS_JACOBIAN_CHECK_H_
