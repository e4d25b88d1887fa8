// File: hand/valve_terminal/pressure_loop.h
//
// One chamber's pressure loop as the valve terminal closes it, level "L1" of README.md: a
// first-order lag towards the setpoint, a rate limit (the valves' flow) and saturation (the
// supply), and the terminal's pressure sensor (noise, ADC quantisation). Gauge pascal. Used by
// the simulated terminal, and by the simulated hand when it closes the loop itself.
//
// Example:
//   PressureLoop loop({.time_constant_s = 0.03});
//   loop.Advance(setpoint_gauge_pa, supply_gauge_pa, dt_s);
//   PressureSensor sensor({}, seed);
//   const double measured = sensor.Measure(loop.pressure_pa(), atmosphere_pa);
#pragma once

#include <cstdint>
#include <random>

namespace plexus::hand::valve {

class PressureLoop {
 public:
  struct Parameters {
    double time_constant_s = 0.03;     // tau_p: the closed loop's lag (bandwidth ~ 5 Hz)
    double max_rate_pa_per_s = 4.0e6;  // |dp/dt| limit: 40 bar/s, the valves' flow into ~10 cm3
  };

  explicit PressureLoop(Parameters parameters) : parameters_(parameters) {}

  // Integrates `dt_s` towards `setpoint_pa` (exact over the step for the lag, then the rate
  // limit), the chamber held in [0, supply_pa]: it cannot go above the supply nor below the
  // atmosphere it vents to.
  void Advance(double setpoint_pa, double supply_pa, double dt_s);
  double pressure_pa() const { return pressure_pa_; }
  void Reset(double pressure_pa = 0.0) { pressure_pa_ = pressure_pa; }
  const Parameters& parameters() const { return parameters_; }

 private:
  Parameters parameters_;
  double pressure_pa_ = 0.0;
};

// The terminal's pressure sensor: absolute pressure with white noise, quantised by a 12-bit ADC
// over [0, full_scale_pa].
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
