// File: common/serial/sequence_tracker.h
//
// Checks that a device's frame counter follows on from one frame to the next, for a counter of
// any unsigned width that wraps (uint32_t for the PneuNet rig, uint16_t for the neck's IMU).
//
// Example:
//   SequenceTracker<std::uint16_t> sequence;
//   const auto order = sequence.Observe(frame.seq);
//   if (order.verdict == SequenceTracker<std::uint16_t>::Verdict::kSkipped) lost += order.missed;
#pragma once

#include <concepts>
#include <limits>
#include <optional>

namespace plexus::serial {

template <std::unsigned_integral Counter>
class SequenceTracker {
 public:
  enum class Verdict {
    kFirst,      // the first frame after a connect or a restart
    kNext,       // seq is one more than the previous one
    kSkipped,    // seq jumped ahead: `missed` frames were lost
    kRestarted,  // seq went back to 0: the device reset without saying so
    kBackwards,  // seq went back elsewhere
    kRepeated,   // the same seq again: old data
  };
  struct Result {
    Verdict verdict = Verdict::kFirst;
    Counter previous = 0;  // the seq before this one (but for kFirst)
    Counter missed = 0;    // kSkipped: how many frames were lost
    bool operator==(const Result&) const = default;
  };

  Result Observe(Counter seq) {
    if (!previous_) {
      previous_ = seq;
      return {Verdict::kFirst};
    }
    const Counter previous = *previous_;
    const auto expected = static_cast<Counter>(previous + 1u);  // wraps, as the device's counter
    previous_ = seq;
    if (seq == expected) return {Verdict::kNext, previous};
    if (seq == previous) return {Verdict::kRepeated, previous};
    if (seq == 0) return {Verdict::kRestarted, previous};
    // Ahead by less than half the counter's range is a gap; further is behind.
    const auto ahead = static_cast<Counter>(seq - expected);
    if (ahead <= std::numeric_limits<Counter>::max() / 2) {
      return {Verdict::kSkipped, previous, ahead};
    }
    return {Verdict::kBackwards, previous};
  }
  // After a hello or a reconnect: the next frame starts a new count.
  void Restart() { previous_.reset(); }

 private:
  std::optional<Counter> previous_;
};

}  // namespace plexus::serial
