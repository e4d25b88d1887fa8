#include "hand/simulated_hand/pressure_loop.h"

#include <gtest/gtest.h>

#include <cmath>

namespace plexus::hand {
namespace {

constexpr double kStep = 1e-3;

// Below the rate limit the loop is the first-order lag: 63.2 % of a small step after tau.
TEST(PressureLoop, SmallStepIsTheFirstOrderLag) {
  PressureLoop loop({.time_constant_s = 0.03, .max_rate_pa_s = 1e9, .max_pa = 2e5});
  for (int k = 0; k < 30; ++k) loop.Advance(1000.0, kStep);
  EXPECT_NEAR(loop.pressure_pa(), 1000.0 * (1.0 - std::exp(-1.0)), 1e-9);
}

// A 2 bar step would start at 2e5 / 0.03 = 6.7e6 Pa/s: it climbs at the 4e6 Pa/s limit first.
TEST(PressureLoop, LargeStepIsRateLimited) {
  PressureLoop loop({.time_constant_s = 0.03, .max_rate_pa_s = 4e6, .max_pa = 3e5});
  for (int k = 0; k < 10; ++k) loop.Advance(2e5, kStep);
  EXPECT_NEAR(loop.pressure_pa(), 4e4, 1e-6);  // 10 ms at 4e6 Pa/s
  for (int k = 0; k < 1000; ++k) loop.Advance(2e5, kStep);
  EXPECT_NEAR(loop.pressure_pa(), 2e5, 1e-3);
}

// The lag's factor is kept between steps of one interval: a step of another interval (and the
// first one's again) is that interval's exact lag all the same.
TEST(PressureLoop, EachIntervalHasItsOwnLag) {
  constexpr double kTau = 0.03;
  PressureLoop loop({.time_constant_s = kTau, .max_rate_pa_s = 1e9, .max_pa = 2e5});
  double expected = 0.0;
  for (const double seconds : {1e-3, 1e-3, 2.5e-4, 1e-3, 0.0, 4e-3}) {
    loop.Advance(1000.0, seconds);
    expected += (1000.0 - expected) * (1.0 - std::exp(-seconds / kTau));
    EXPECT_EQ(loop.pressure_pa(), expected) << seconds;
  }
}

TEST(PressureLoop, SetpointIsClampedToTheRange) {
  PressureLoop loop({.time_constant_s = 0.01, .max_rate_pa_s = 1e9, .max_pa = 2e5});
  for (int k = 0; k < 1000; ++k) loop.Advance(5e5, kStep);
  EXPECT_NEAR(loop.pressure_pa(), 2e5, 1e-6);
  for (int k = 0; k < 1000; ++k) loop.Advance(-1e5, kStep);
  EXPECT_NEAR(loop.pressure_pa(), 0.0, 1e-6);
}

}  // namespace
}  // namespace plexus::hand
