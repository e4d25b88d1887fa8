#include "hand/valve_terminal/pressure_sensor.h"

#include <gtest/gtest.h>

#include <cmath>

namespace plexus::hand::valve {
namespace {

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
