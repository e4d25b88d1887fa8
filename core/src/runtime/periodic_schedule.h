// When the activations of a periodic component are due. Activation k (k = 1, 2, ...) is due at
// start + round(k * 1e9 / rate): computed from k, not accumulated, so that a rate whose period
// is no whole number of nanoseconds (30 Hz) does not drift. Without a rate (a period set in
// nanoseconds), at start + k * period.
#pragma once

#include <cstdint>

#include "plexus/time.h"

namespace plexus::internal {

struct PeriodicSchedule {
  TimeNs start_ns = 0;
  double rate_hz = 0.0;  // exact rate; 0: use period_ns
  TimeNs period_ns = 0;

  // Inline: the executor asks after every periodic step. A rate whose period is a whole number
  // of nanoseconds (1 kHz, 40 Hz, ...) is that period exactly: an integer product, exact at any
  // activation count and cheaper than the rounding.
  TimeNs DueTime(std::uint64_t activation) const {
    if (rate_hz <= 0 || static_cast<double>(period_ns) * rate_hz == 1e9) {
      return start_ns + static_cast<TimeNs>(activation) * period_ns;
    }
    return RoundedDueTime(activation);
  }
  // The first activation due strictly after `now_ns`: where a component that fell behind goes on
  // (the activations due meanwhile, one due exactly now included, are skipped). As fast for a
  // tick hours late as for one a period late.
  std::uint64_t FirstActivationAfter(TimeNs now_ns) const;

 private:
  TimeNs RoundedDueTime(std::uint64_t activation) const;
};

}  // namespace plexus::internal
