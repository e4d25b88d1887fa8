#include "runtime/cycle_clock.h"

#include <time.h>

#include <fstream>
#include <string>

namespace plexus::internal {

std::uint64_t CycleClock::MonotonicNs() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000ull +
         static_cast<std::uint64_t>(ts.tv_nsec);
}

namespace {
bool HasInvariantTsc() {
#if defined(__x86_64__)
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line)) {
    if (line.rfind("flags", 0) == 0) {
      return line.find(" constant_tsc") != std::string::npos &&
             line.find(" nonstop_tsc") != std::string::npos;
    }
  }
#endif
  return false;
}
struct Calibration {
  bool use_tsc = false;
  double ns_per_tick = 1.0;
};

Calibration Calibrate() {
  Calibration calibration{.use_tsc = HasInvariantTsc()};
#if defined(__x86_64__)
  if (!calibration.use_tsc) return calibration;
  // Against CLOCK_MONOTONIC over 5 ms; step times need percent accuracy, not better.
  const std::uint64_t ns_start = CycleClock::MonotonicNs();
  const std::uint64_t tsc_start = __rdtsc();
  while (CycleClock::MonotonicNs() - ns_start < 5'000'000) {
  }
  const std::uint64_t ns_elapsed = CycleClock::MonotonicNs() - ns_start;
  const std::uint64_t tsc_elapsed = __rdtsc() - tsc_start;
  calibration.ns_per_tick = static_cast<double>(ns_elapsed) / static_cast<double>(tsc_elapsed);
#endif
  return calibration;
}
}  // namespace

// Once per process, not per executor: a process that runs many short hosts one after another
// (the PneuNet campaign, a host per 10 ms trial) spent half its time in the 5 ms calibration.
CycleClock::CycleClock() {
  static const Calibration calibration = Calibrate();  // thread-safe initialisation
  use_tsc_ = calibration.use_tsc;
  ns_per_tick_ = calibration.ns_per_tick;
}

}  // namespace plexus::internal
