#include "hand/valve_terminal/pressure_sensor.h"

#include <algorithm>
#include <cmath>

namespace plexus::hand::valve {

double PressureSensor::lsb_pa() const {
  return parameters_.full_scale_pa / static_cast<double>(1 << parameters_.bits);
}

double PressureSensor::Measure(double gauge_pa, double atmosphere_pa) {
  const double absolute = gauge_pa + atmosphere_pa + parameters_.noise_rms_pa * noise_(random_);
  const double top = static_cast<double>((1 << parameters_.bits) - 1);
  return std::clamp(std::round(absolute / lsb_pa()), 0.0, top) * lsb_pa();
}

}  // namespace plexus::hand::valve
