// File: common/serial/link_health.h
//
// What a serial driver's link thread counts and its Step() publishes as plexus::msg::LinkHealth
// (idl/diagnostics.idl), and the rate limit on the fault lines it logs. Each counter has one
// writer, the link thread; Step() reads them with relaxed loads, which allocates and locks
// nothing.
//
// Example:
//   LinkCounters counters;                       // a member of the driver
//   LinkCounters::Increment(counters.truncated);  // link thread
//   counters.CountFault(stream_fault);            // link thread: a receiver's StreamFault
//   msg::LinkHealth health;
//   counters.CopyTo(health);                     // Step()
//   health_.Write(health);
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>

#include "plexus/msg/diagnostics.h"

namespace plexus::serial {

struct LinkCounters {
  std::atomic<bool> connected{false};
  std::atomic<bool> stale{true};
  std::atomic<std::uint64_t> frames_ok{0}, frames_sent{0}, send_failures{0}, bad_checksum{0},
      malformed{0}, truncated{0}, bytes_discarded{0}, sequence_gaps{0}, frames_missed{0},
      device_resets{0}, connects{0}, disconnects{0}, stale_events{0};

  // One writer: a load and a store, not a read-modify-write.
  static void Increment(std::atomic<std::uint64_t>& counter, std::uint64_t by = 1) {
    counter.store(counter.load(std::memory_order_relaxed) + by, std::memory_order_relaxed);
  }

  // A protocol receiver's StreamFault: its kind's counter and the bytes it discarded. Each
  // protocol has its own FaultKind (what is garbage or malformed is its own), with these four.
  template <typename StreamFault>
  void CountFault(const StreamFault& fault) {
    using Kind = decltype(fault.kind);
    switch (fault.kind) {
      case Kind::kGarbage:
        break;  // counted in bytes only
      case Kind::kTruncated:
        Increment(truncated);
        break;
      case Kind::kBadChecksum:
        Increment(bad_checksum);
        break;
      case Kind::kMalformed:
        Increment(malformed);
        break;
    }
    Increment(bytes_discarded, fault.bytes);
  }

  // Disconnected, stale, every count 0 (before the link thread starts).
  void Reset() {
    connected = false;
    stale = true;
    for (std::atomic<std::uint64_t>* counter :
         {&frames_ok, &frames_sent, &send_failures, &bad_checksum, &malformed, &truncated,
          &bytes_discarded, &sequence_gaps, &frames_missed, &device_resets, &connects, &disconnects,
          &stale_events}) {
      counter->store(0);
    }
  }

  void CopyTo(msg::LinkHealth& health) const {
    const auto count = [](const std::atomic<std::uint64_t>& counter) {
      return static_cast<unsigned long long>(counter.load(std::memory_order_relaxed));
    };
    health.connected(connected.load(std::memory_order_relaxed));
    health.stale(stale.load(std::memory_order_relaxed));
    health.frames_ok(count(frames_ok));
    health.frames_sent(count(frames_sent));
    health.send_failures(count(send_failures));
    health.bad_checksum(count(bad_checksum));
    health.malformed(count(malformed));
    health.truncated(count(truncated));
    health.bytes_discarded(count(bytes_discarded));
    health.sequence_gaps(count(sequence_gaps));
    health.frames_missed(count(frames_missed));
    health.device_resets(count(device_resets));
    health.connects(count(connects));
    health.disconnects(count(disconnects));
    health.stale_events(count(stale_events));
  }
};

// At most `per_second` fault lines in each second of the link thread's clock; the ones left out
// are counted, for one line saying how many once the second is over.
class FaultLogLimiter {
 public:
  using Clock = std::chrono::steady_clock;

  explicit FaultLogLimiter(int per_second = 10) : per_second_(per_second) {}

  // Whether a fault line may be logged now (false: it is counted as left out). Call Rollover()
  // before it, to log how many the second before left out: Admit() starts a new window too.
  bool Admit(Clock::time_point now) {
    Rollover(now);
    if (logged_ >= per_second_) {
      ++suppressed_;
      return false;
    }
    ++logged_;
    return true;
  }
  // Once a second has passed since the window began: how many lines its window left out, and
  // a new window; 0 otherwise.
  std::uint64_t Rollover(Clock::time_point now) {
    if (now - window_ < std::chrono::seconds(1)) return 0;
    const std::uint64_t left_out = suppressed_;
    window_ = now;
    logged_ = 0;
    suppressed_ = 0;
    return left_out;
  }

 private:
  int per_second_;
  Clock::time_point window_{};
  int logged_ = 0;
  std::uint64_t suppressed_ = 0;
};

}  // namespace plexus::serial
