#include "hand/simulated_hand/pressure_loop.h"

#include <algorithm>
#include <cmath>

namespace plexus::hand {

void PressureLoop::Advance(double setpoint_pa, double seconds) {
  const double target = std::clamp(setpoint_pa, 0.0, parameters_.max_pa);
  // The interval is the same substep after substep: its exponential once.
  if (seconds != lag_seconds_) {
    lag_seconds_ = seconds;
    lag_factor_ = 1.0 - std::exp(-seconds / parameters_.time_constant_s);
  }
  const double lagged = (target - pressure_pa_) * lag_factor_;
  const double limit = parameters_.max_rate_pa_s * seconds;
  pressure_pa_ += std::clamp(lagged, -limit, limit);
}

}  // namespace plexus::hand
