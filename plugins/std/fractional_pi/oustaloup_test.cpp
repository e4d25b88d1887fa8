#include "std/fractional_pi/oustaloup.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "plexus/testing/allocation_counter.h"

namespace plexus::std_blocks {
namespace {

constexpr double kDegrees = 180.0 / std::numbers::pi;

TEST(Oustaloup, HasTwoNPlusOneSections) {
  EXPECT_EQ(Oustaloup(0.5, {.low = 0.01, .high = 100.0}, 3).sections(), 7u);
  EXPECT_EQ(Oustaloup(0.5, {.low = 0.01, .high = 100.0}, 0).sections(), 1u);
}

TEST(Oustaloup, FollowsTheFractionalOperatorInsideItsBand) {
  // s^0.2 over 0.01 .. 100 rad/s with 7 sections: phase 18 deg and gain w^0.2 a decade inside
  // the band, within the approximation's ripple (about 1.1 deg with 7 sections over 4 decades).
  const Oustaloup approximation(0.2, {.low = 0.01, .high = 100.0}, 3);
  for (const double w : {0.1, 1.0, 10.0}) {
    const std::complex<double> response = approximation.Response({0.0, w});
    EXPECT_NEAR(std::arg(response) * kDegrees, 18.0, 1.2) << "w = " << w;
    EXPECT_NEAR(std::abs(response) / std::pow(w, 0.2), 1.0, 0.01) << "w = " << w;
  }
  // Outside the band it flattens to the constant ends.
  EXPECT_NEAR(std::abs(approximation.Response({0.0, 1e-6})), std::pow(0.01, 0.2), 1e-3);
  EXPECT_NEAR(std::abs(approximation.Response({0.0, 1e6})), std::pow(100.0, 0.2), 1e-2);
}

TEST(Oustaloup, DiscretisedFilterKeepsTheContinuousDcGain) {
  // Tustin maps s = 0 to z = 1: a held input settles at Response(0) times it.
  Oustaloup approximation(-0.3, {.low = 0.1, .high = 50.0}, 2);
  approximation.SetPeriod(0.01);
  double y = 0.0;
  for (int n = 0; n < 200'000; ++n) y = approximation.Step(2.0);
  EXPECT_NEAR(y, 2.0 * std::real(approximation.Response(0.0)), 1e-6 * std::abs(y));
}

TEST(Oustaloup, StepsAllocateNothing) {
  Oustaloup approximation(0.1, {.low = 0.01, .high = 100.0}, 3);
  approximation.SetPeriod(0.01);
  const plexus::testing::AllocationScope scope;
  double sum = 0.0;
  for (int n = 0; n < 10'000; ++n) sum += approximation.Step(std::sin(0.01 * n));
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace plexus::std_blocks
