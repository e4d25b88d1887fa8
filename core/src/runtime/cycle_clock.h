// A cheap monotonic clock for timing steps: one TSC read (~8 ns here) instead of clock_gettime
// (~30 ns under kvm-clock), which matters when the executor times every step of 1000 components.
// Used only where the CPU reports an invariant TSC; clock_gettime otherwise.
#pragma once

#include <cstdint>

#if defined(__x86_64__)
#include <x86intrin.h>
#endif

namespace plexus::internal {

class CycleClock {
 public:
  CycleClock();
  // Ticks. Inline: the executor reads it after every step.
  std::uint64_t Now() const {
#if defined(__x86_64__)
    if (use_tsc_) return __rdtsc();
#endif
    return MonotonicNs();
  }
  // CLOCK_MONOTONIC in nanoseconds: the ticks without an invariant TSC.
  static std::uint64_t MonotonicNs();
  std::uint64_t TicksToNs(std::uint64_t ticks) const {
    return static_cast<std::uint64_t>(static_cast<double>(ticks) * ns_per_tick_);
  }

 private:
  bool use_tsc_ = false;
  double ns_per_tick_ = 1.0;
};

}  // namespace plexus::internal
