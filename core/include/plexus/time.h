// File: plexus/time.h
//
// Time in Plexus is an integer count of nanoseconds on the graph clock: the wall clock's
// CLOCK_MONOTONIC in a real-time run, the simulated clock (starting at 0) in a lockstep run.
// Components never read a system clock themselves; they get the time from their StepContext, so
// that the same component runs unchanged in both.
#pragma once

#include <cstdint>

namespace plexus {

using TimeNs = std::int64_t;

constexpr TimeNs kNsPerSecond = 1'000'000'000;

constexpr double NsToSeconds(TimeNs ns) { return static_cast<double>(ns) * 1e-9; }
constexpr TimeNs SecondsToNs(double seconds) {
  return static_cast<TimeNs>(seconds * 1e9 + (seconds >= 0 ? 0.5 : -0.5));
}

// What the host hands to every Step() call.
struct StepContext {
  // Graph time of this step.
  TimeNs now_ns = 0;
  // Time since this component's previous step as it really happened (the measured sample
  // interval, which a controller should integrate with), or the nominal period on the first step.
  TimeNs dt_ns = 0;
  // Nominal period of a periodic component; 0 for a component triggered by an input.
  TimeNs period_ns = 0;
  // Number of steps before this one since activation.
  std::uint64_t step_index = 0;
};

}  // namespace plexus
