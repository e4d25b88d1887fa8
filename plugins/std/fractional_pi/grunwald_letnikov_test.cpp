#include "std/fractional_pi/grunwald_letnikov.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "plexus/testing/allocation_counter.h"

namespace plexus::std_blocks {
namespace {

using ::testing::ElementsAre;

TEST(GrunwaldLetnikov, CoefficientsOfIntegerOrdersAreTheBackwardDifferenceAndTheRunningSum) {
  EXPECT_THAT(GrunwaldLetnikov(1.0, 4).coefficients(), ElementsAre(1.0, -1.0, 0.0, 0.0));
  EXPECT_THAT(GrunwaldLetnikov(-1.0, 4).coefficients(), ElementsAre(1.0, 1.0, 1.0, 1.0));
  EXPECT_THAT(GrunwaldLetnikov(0.0, 3).coefficients(), ElementsAre(1.0, 0.0, 0.0));
}

TEST(GrunwaldLetnikov, CoefficientsAreTheBinomialsOfTheFractionalOrder) {
  // (1 - q)^-0.5 = 1 + q/2 + 3 q^2/8 + 5 q^3/16 + ...
  EXPECT_THAT(GrunwaldLetnikov(-0.5, 4).coefficients(), ElementsAre(1.0, 0.5, 0.375, 0.3125));
}

// The half integral of a unit step is t^0.5 / Gamma(1.5); Grünwald-Letnikov is first-order
// accurate, so halving h about halves the error.
double HalfIntegralErrorAtOneSecond(double h) {
  const int steps = static_cast<int>(std::lround(1.0 / h));
  GrunwaldLetnikov half(-0.5, static_cast<std::size_t>(steps + 1));
  half.SetPeriod(h);
  double y = 0.0;
  for (int n = 0; n <= steps; ++n) y = half.Step(1.0);
  return std::abs(y - 1.0 / std::tgamma(1.5));
}

TEST(GrunwaldLetnikov, ConvergesToTheExactFractionalIntegralAtFirstOrder) {
  const double coarse = HalfIntegralErrorAtOneSecond(0.01);
  const double fine = HalfIntegralErrorAtOneSecond(0.005);
  EXPECT_LT(coarse, 0.01);
  EXPECT_NEAR(coarse / fine, 2.0, 0.1);
}

TEST(GrunwaldLetnikov, ForgetsSamplesOlderThanItsMemory) {
  GrunwaldLetnikov integral(-1.0, 3);  // a running sum over the last three samples
  integral.SetPeriod(1.0);
  EXPECT_EQ(integral.Step(1.0), 1.0);
  EXPECT_EQ(integral.Step(2.0), 3.0);
  EXPECT_EQ(integral.Step(4.0), 7.0);
  EXPECT_EQ(integral.Step(8.0), 14.0);  // the first sample has left the memory
  EXPECT_EQ(integral.Step(0.0), 12.0);
  integral.Reset();
  EXPECT_EQ(integral.Step(1.0), 1.0);
}

TEST(GrunwaldLetnikov, StepsAllocateNothing) {
  GrunwaldLetnikov operation(0.2, 400);
  operation.SetPeriod(0.01);
  const plexus::testing::AllocationScope scope;
  double sum = 0.0;
  for (int n = 0; n < 10'000; ++n) sum += operation.Step(std::sin(0.01 * n));
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace plexus::std_blocks
