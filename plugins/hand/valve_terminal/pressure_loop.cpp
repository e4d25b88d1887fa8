#include "hand/valve_terminal/pressure_loop.h"

#include <algorithm>
#include <cmath>

namespace plexus::hand::valve {

void PressureLoop::Advance(double setpoint_pa, double supply_pa, double dt_s) {
  const double ceiling = std::max(supply_pa, 0.0);
  const double target = std::clamp(setpoint_pa, 0.0, ceiling);
  const double lag =
      (target - pressure_pa_) * (1.0 - std::exp(-dt_s / parameters_.time_constant_s));
  const double limit = parameters_.max_rate_pa_per_s * dt_s;
  pressure_pa_ = std::clamp(pressure_pa_ + std::clamp(lag, -limit, limit), 0.0, ceiling);
}

double PressureSensor::lsb_pa() const {
  return parameters_.full_scale_pa / static_cast<double>(1 << parameters_.bits);
}

double PressureSensor::Measure(double gauge_pa, double atmosphere_pa) {
  const double absolute = gauge_pa + atmosphere_pa + parameters_.noise_rms_pa * noise_(random_);
  const double code = std::clamp(std::round(absolute / lsb_pa()), 0.0,
                                 static_cast<double>((1 << parameters_.bits) - 1));
  return code * lsb_pa();
}

}  // namespace plexus::hand::valve
