// What the executor is stepping right now, for the watchdog (another thread of the host) and the
// supervisor (another process, which reads it from a shared memory page after the host died).
// Lock-free atomics only, so that it works in a MAP_SHARED page and a reader never waits for the
// executor.
#pragma once

#include <atomic>
#include <cstdint>

#include "plexus/time.h"

namespace plexus::internal {

struct StepRecord {
  // 0 while no component steps; otherwise the step's start on the cycle clock (modulo 2^48: a
  // step would have to last days for that to wrap) and the component's index in the schedule,
  // packed into one word so that a reader never sees the start of one step with the component
  // of another.
  std::atomic<std::uint64_t> stepping{0};
  // The graph time of that step (or of the latest one).
  std::atomic<TimeNs> graph_time_ns{0};
  // The graph time at which the run started.
  std::atomic<TimeNs> run_start_ns{0};

  static constexpr std::uint64_t kComponentBits = 16;
  static constexpr std::uint64_t kMaxComponents = (std::uint64_t{1} << kComponentBits) - 2;
  static constexpr std::uint64_t kTickMask = (std::uint64_t{1} << (64 - kComponentBits)) - 1;

  static std::uint64_t Pack(std::uint64_t start_ticks, std::size_t component) {
    return (start_ticks & kTickMask) << kComponentBits | (component + 1);
  }
  // -1 when idle.
  static long Component(std::uint64_t stepping) {
    return static_cast<long>(stepping & ((std::uint64_t{1} << kComponentBits) - 1)) - 1;
  }
  // Ticks from the step's start to `now_ticks` (same cycle clock), modulo 2^48.
  static std::uint64_t ElapsedTicks(std::uint64_t stepping, std::uint64_t now_ticks) {
    return ((now_ticks & kTickMask) - (stepping >> kComponentBits)) & kTickMask;
  }
};

static_assert(std::atomic<std::uint64_t>::is_always_lock_free);
static_assert(std::atomic<TimeNs>::is_always_lock_free);

}  // namespace plexus::internal
