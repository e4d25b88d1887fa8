// File: hand/simulated_hand/pressure_loop.h
//
// One chamber's pressure behind the valve terminal's own pressure loop (README.md, "Pressure"):
// a first-order lag toward the setpoint, saturated to [0, max_pa], with its rate limited by what
// the valves can flow. Gauge pressure, Pa. Deterministic; nothing allocates.
#pragma once

namespace plexus::hand {

struct PressureLoopParameters {
  double time_constant_s = 0.03;  // the loop's lag, tau_p
  double max_rate_pa_s = 4e6;     // |dp/dt| the valves allow (40 bar/s)
  double max_pa = 2e5;            // setpoints are clamped to [0, max_pa]
};

class PressureLoop {
 public:
  explicit PressureLoop(const PressureLoopParameters& parameters = {}) : parameters_(parameters) {}

  // tau dp/dt = clamp(setpoint) - p with |dp/dt| <= max_rate, over `seconds`: the lag's exact
  // step, then the rate limit on that step's change.
  void Advance(double setpoint_pa, double seconds);
  double pressure_pa() const { return pressure_pa_; }
  void Reset(double pressure_pa = 0.0) { pressure_pa_ = pressure_pa; }

 private:
  PressureLoopParameters parameters_;
  double pressure_pa_ = 0.0;
  double lag_seconds_ = 0.0;  // the interval lag_factor_ is of
  double lag_factor_ = 0.0;   // 1 - exp(-lag_seconds_ / tau_p)
};

}  // namespace plexus::hand
