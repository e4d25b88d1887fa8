#include "hand/valve_terminal/pressure_loop.h"

#include <gtest/gtest.h>

#include <cmath>

namespace plexus::hand::valve {
namespace {

TEST(PressureLoop, FollowsAFirstOrderLagBelowTheRateLimit) {
  PressureLoop loop({.time_constant_s = 0.03, .max_rate_pa_per_s = 1.0e9});
  for (int k = 0; k < 30; ++k) loop.Advance(1.0e4, 5.0e5, 0.001);
  EXPECT_NEAR(loop.pressure_pa(), 1.0e4 * (1.0 - std::exp(-1.0)), 1e-6);
}

TEST(PressureLoop, RampsAtTheRateLimitForALargeStep) {
  PressureLoop loop({.time_constant_s = 0.03, .max_rate_pa_per_s = 4.0e6});
  for (int k = 0; k < 10; ++k) loop.Advance(2.0e5, 5.0e5, 0.001);
  EXPECT_NEAR(loop.pressure_pa(), 4.0e4, 1e-6);  // 10 ms at 40 bar/s
}

TEST(PressureLoop, SaturatesAtTheSupplyAndTheAtmosphere) {
  PressureLoop loop({});
  for (int k = 0; k < 2000; ++k) loop.Advance(9.0e5, 3.0e5, 0.001);
  EXPECT_NEAR(loop.pressure_pa(), 3.0e5, 1e-6);
  for (int k = 0; k < 2000; ++k) loop.Advance(-1.0e5, 3.0e5, 0.001);
  EXPECT_NEAR(loop.pressure_pa(), 0.0, 1e-6);
}

TEST(PressureSensor, QuantisesToTwelveBitsWithNoiseOfItsRms) {
  PressureSensor sensor({.noise_rms_pa = 200.0}, 5);
  const double lsb = sensor.lsb_pa();
  EXPECT_NEAR(lsb, 7.0e5 / 4096.0, 1e-9);
  double sum = 0.0, sum_sq = 0.0;
  constexpr int kN = 20000;
  for (int k = 0; k < kN; ++k) {
    const double reading = sensor.Measure(5.0e4, 101325.0);
    EXPECT_NEAR(std::remainder(reading, lsb), 0.0, 1e-6 * lsb);
    sum += reading - 151325.0;
    sum_sq += (reading - 151325.0) * (reading - 151325.0);
  }
  const double mean = sum / kN;
  EXPECT_NEAR(mean, 0.0, 10.0);
  // Noise and quantisation add: 200^2 + lsb^2/12.
  EXPECT_NEAR(std::sqrt(sum_sq / kN - mean * mean), std::sqrt(200.0 * 200.0 + lsb * lsb / 12.0),
              10.0);
}

}  // namespace
}  // namespace plexus::hand::valve
