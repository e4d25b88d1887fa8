#include "runtime/periodic_schedule.h"

#include <algorithm>
#include <cmath>

namespace plexus::internal {

TimeNs PeriodicSchedule::DueTime(std::uint64_t activation) const {
  // A rate whose period is a whole number of nanoseconds (1 kHz, 40 Hz, ...) is that period
  // exactly: an integer product, exact at any activation count and cheaper than the rounding
  // (which an executor runs once per step).
  if (rate_hz <= 0 || static_cast<double>(period_ns) * rate_hz == 1e9) {
    return start_ns + static_cast<TimeNs>(activation) * period_ns;
  }
  return start_ns +
         static_cast<TimeNs>(std::llround(static_cast<double>(activation) * 1e9 / rate_hz));
}

std::uint64_t PeriodicSchedule::FirstActivationAfter(TimeNs now_ns) const {
  // An estimate from the rate, then corrected by at most a step or two for DueTime()'s rounding.
  const auto elapsed = static_cast<double>(now_ns - start_ns);
  const double estimate =
      rate_hz > 0 ? elapsed * rate_hz / 1e9 : elapsed / static_cast<double>(period_ns);
  std::uint64_t activation = static_cast<std::uint64_t>(std::max(0.0, std::floor(estimate))) + 1;
  while (DueTime(activation) <= now_ns) ++activation;
  while (activation > 1 && DueTime(activation - 1) > now_ns) --activation;
  return activation;
}

}  // namespace plexus::internal
