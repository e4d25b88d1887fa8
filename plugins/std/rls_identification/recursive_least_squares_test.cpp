#include "std/rls_identification/recursive_least_squares.h"

#include <gtest/gtest.h>

#include <cmath>

namespace plexus::std_blocks {
namespace {

TEST(RecursiveLeastSquares, NoiselessDataGiveTheParameters) {
  RecursiveLeastSquares rls({.forgetting = 1.0});
  rls.Reset({0.0, 0.0}, 1e6);
  for (int n = 0; n < 50; ++n) {
    const RecursiveLeastSquares::Vector phi{std::sin(0.7 * n), std::cos(0.3 * n)};
    rls.Update(phi, 0.8 * phi[0] - 1.5 * phi[1]);
  }
  EXPECT_NEAR(rls.theta()[0], 0.8, 1e-6);
  EXPECT_NEAR(rls.theta()[1], -1.5, 1e-6);
}

TEST(RecursiveLeastSquares, CovarianceDoesNotWindUpWithoutExcitation) {
  // phi = 0 carries no information: plain forgetting would multiply P by 1/0.95 every step
  // (1e222 after 10 000 steps); the trace bound suspends it.
  RecursiveLeastSquares rls({.forgetting = 0.95, .max_trace = 100.0});
  rls.Reset({1.0, 2.0}, 10.0);
  for (int n = 0; n < 10'000; ++n) rls.Update({0.0, 0.0}, 0.0);
  EXPECT_NEAR(rls.trace(), 100.0, 1e-9);
  EXPECT_EQ(rls.theta()[0], 1.0);
  EXPECT_EQ(rls.theta()[1], 2.0);
  // With excitation the forgetting works as before: P shrinks, then settles.
  for (int n = 0; n < 1000; ++n) rls.Update({std::sin(0.9 * n), 1.0}, 0.0);
  EXPECT_LT(rls.trace(), 1.0);
}

TEST(RecursiveLeastSquares, KeepsTheCovarianceSymmetric) {
  RecursiveLeastSquares rls({.forgetting = 0.98});
  rls.Reset({0.0, 0.0}, 1000.0);
  for (int n = 0; n < 5000; ++n) rls.Update({std::sin(0.1 * n), std::cos(0.37 * n)}, 1.0);
  EXPECT_EQ(rls.covariance()[0][1], rls.covariance()[1][0]);
}

}  // namespace
}  // namespace plexus::std_blocks
