#include "runtime/periodic_schedule.h"

#include <algorithm>
#include <cmath>

namespace plexus::internal {

TimeNs PeriodicSchedule::RoundedDueTime(std::uint64_t activation) const {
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
