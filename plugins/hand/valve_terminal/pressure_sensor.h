// File: hand/valve_terminal/pressure_sensor.h
//
// The simulated terminal's pressure sensor: a chamber's absolute pressure with white noise,
// quantised by a 12-bit ADC over [0, full_scale_pa] (README.md, "The pressure loop"). The loop
// itself is the simulated hand's PressureLoop (hand/simulated_hand/pressure_loop.h), shared.
//
// Example:
//   PressureSensor sensor({}, seed);
//   const double absolute_pa = sensor.Measure(loop.pressure_pa(), atmosphere_pa);
#pragma once

#include <cstdint>
#include <random>

namespace plexus::hand::valve {

class PressureSensor {
 public:
  struct Parameters {
    double noise_rms_pa = 200.0;   // 2 mbar
    double full_scale_pa = 7.0e5;  // absolute; 12 bits: one LSB = 171 Pa
    int bits = 12;
  };

  PressureSensor(Parameters parameters, std::uint64_t seed)
      : parameters_(parameters), random_(seed) {}

  // The absolute reading of a chamber at `gauge_pa`.
  double Measure(double gauge_pa, double atmosphere_pa);
  double lsb_pa() const;

 private:
  Parameters parameters_;
  std::mt19937_64 random_;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

}  // namespace plexus::hand::valve
