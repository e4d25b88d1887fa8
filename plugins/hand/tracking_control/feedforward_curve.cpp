#include "hand/tracking_control/feedforward_curve.h"

#include <cmath>
#include <string>
#include <utility>

#include "plexus/parameters.h"

namespace plexus::hand {

Result<FeedforwardTable> FitFeedforward(const std::vector<double>& pressures_pa,
                                        const std::vector<double>& up_rad,
                                        const std::vector<double>& down_rad, double min_rise_rad) {
  const std::size_t n = pressures_pa.size();
  if (up_rad.size() != n || down_rad.size() != n) {
    return Status::InvalidArgument(
        "a sweep needs an up and a down angle per pressure: " + std::to_string(n) + " pressures, " +
        std::to_string(up_rad.size()) + " up, " + std::to_string(down_rad.size()) + " down");
  }
  if (n < 2) return Status::InvalidArgument("a sweep needs at least two pressures");
  if (!(min_rise_rad >= 0.0)) {
    return Status::InvalidArgument("min_rise_rad must be >= 0 (it is " +
                                   FormatParameterValue(min_rise_rad) + ")");
  }
  FeedforwardTable table;
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(pressures_pa[k]) || !std::isfinite(up_rad[k]) ||
        !std::isfinite(down_rad[k])) {
      return Status::InvalidArgument("sweep point " + std::to_string(k) + " is not finite");
    }
    if (k > 0 && !(pressures_pa[k] > pressures_pa[k - 1])) {
      return Status::InvalidArgument("sweep pressures must increase: pressure " +
                                     std::to_string(k) + " (" +
                                     FormatParameterValue(pressures_pa[k]) + " Pa) is not above " +
                                     FormatParameterValue(pressures_pa[k - 1]) + " Pa");
    }
    // The hysteresis loop's middle: the same angle on the way up and down.
    const double mean = 0.5 * (up_rad[k] + down_rad[k]);
    if (!table.angles_rad.empty() && !(mean >= table.angles_rad.back() + min_rise_rad)) continue;
    table.angles_rad.push_back(mean);
    table.pressures_pa.push_back(pressures_pa[k]);
  }
  if (table.angles_rad.size() < 2) {
    return Status::InvalidArgument("the angle does not rise over the sweep (by " +
                                   FormatParameterValue(min_rise_rad) +
                                   " rad at least): nothing to invert");
  }
  return table;
}

Result<std_blocks::PiecewiseLinear> MakeFeedforward(std::string_view dof,
                                                    std::vector<double> angles_rad,
                                                    std::vector<double> pressures_pa) {
  const std::string name(dof);
  for (std::size_t i = 1; i < pressures_pa.size(); ++i) {
    if (pressures_pa[i] < pressures_pa[i - 1]) {
      return Status::InvalidArgument(
          "feedforward_pressures_" + name + " must not decrease (a monotone curve): value " +
          std::to_string(i) + " (" + FormatParameterValue(pressures_pa[i]) + ") is below value " +
          std::to_string(i - 1) + " (" + FormatParameterValue(pressures_pa[i - 1]) + ")");
    }
  }
  return std_blocks::PiecewiseLinear::Create(std::move(angles_rad), std::move(pressures_pa),
                                             "feedforward_angles_" + name,
                                             "feedforward_pressures_" + name);
}

}  // namespace plexus::hand
