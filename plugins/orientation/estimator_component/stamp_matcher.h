// File: orientation/estimator_component/stamp_matcher.h
//
// Pairs the samples of several inputs by their stamps, for a component that takes one sample of
// each per update (orientation/FingerMekf: a finger's three IMUs; hand/JointAngles: eleven
// estimates). In one graph the inputs of a tick come together; over DDS each topic's sample may
// arrive in a tick of its own and in any order, so each input's newest few samples are kept until
// every input has one of the same instant. A hub reads its sensors one after the other, input 0
// (the palm) first, and stamps each with its own read time: the others of its frame follow input
// 0's by up to the frame's span. So an instant is a window about the frame's middle, input 0's
// stamp plus half the span, with a tolerance either side; with the tolerance half the period the
// windows of successive frames tile the time line, and every sample belongs to one frame, whatever
// the span (below a period). An input that has no
// sample of an instant by input 0's next one is missing from it, so that one silent sensor does
// not stop the others. Fixed storage: nothing allocates.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace plexus::orientation {

template <typename Message, std::size_t kInputs, std::size_t kHistory = 4>
class StampMatcher {
 public:
  // Samples pair when their stamps are at most `tolerance_ns` from the frame's middle, input 0's
  // stamp plus half of `span_ns` (how long after input 0 the frame's last read comes; 0: all
  // read at once). With a zero tolerance and span, equal stamps only.
  void SetWindow(std::uint64_t tolerance_ns, std::uint64_t span_ns) {
    tolerance_ns_ = static_cast<std::int64_t>(tolerance_ns);
    center_ns_ = static_cast<std::int64_t>(span_ns / 2);
  }

  void Clear() {
    counts_ = {};
    dropped_ = 0;
    missing_ = 0;
  }

  // Keeps `message` as input `input`'s newest; when its history is full the oldest goes (dropped).
  void Push(std::size_t input, const Message& message) {
    std::array<Message, kHistory>& kept = kept_[input];
    std::size_t& count = counts_[input];
    if (count == kHistory) {
      Remove(input, 0);
      ++dropped_;
    }
    kept[count++] = message;
  }

  // Input 0's oldest sample with, from each other input, the oldest sample near it: all into
  // `matched` (input order), present[i] true for each input that had one, and true, when every
  // input had one or input 0 holds a later sample as well (its oldest's partners had a period to
  // come: the inputs without one are missing). Else false. Each input's samples older than the
  // instant go (dropped): nothing can pair them any more.
  bool Pop(std::array<Message, kInputs>& matched, std::array<bool, kInputs>& present) {
    if (counts_[0] == 0) return false;
    const std::uint64_t stamp = kept_[0][0].header().stamp_ns();
    std::array<std::size_t, kInputs> at{};
    bool complete = true;
    for (std::size_t input = 0; input < kInputs; ++input) {
      present[input] = Find(input, stamp, at[input]);
      complete = complete && present[input];
    }
    if (!complete && counts_[0] < 2) return false;
    for (std::size_t input = 0; input < kInputs; ++input) {
      if (present[input]) {
        matched[input] = kept_[input][at[input]];
        // The match and everything before it leave; only those before it are drops.
        dropped_ += at[input];
        for (std::size_t n = 0; n <= at[input]; ++n) Remove(input, 0);
        continue;
      }
      ++missing_;
      // Samples of this input before the instant can pair with no later one of input 0.
      while (counts_[input] > 0 && Offset(kept_[input][0], stamp) < -tolerance_ns_) {
        Remove(input, 0);
        ++dropped_;
      }
    }
    return true;
  }

  // Since Clear(): inputs missing from an instant Pop gave.
  std::uint64_t missing() const { return missing_; }
  // Samples that left unmatched since Clear().
  std::uint64_t dropped() const { return dropped_; }

 private:
  // How far `message` is from the middle of the frame whose input 0 is stamped `stamp`.
  std::int64_t Offset(const Message& message, std::uint64_t stamp) const {
    return static_cast<std::int64_t>(message.header().stamp_ns() - stamp) - center_ns_;
  }
  // The oldest sample of `input` within the window of input 0's `stamp`.
  bool Find(std::size_t input, std::uint64_t stamp, std::size_t& at) const {
    for (std::size_t k = 0; k < counts_[input]; ++k) {
      const std::int64_t offset = Offset(kept_[input][k], stamp);
      if (offset >= -tolerance_ns_ && offset <= tolerance_ns_) {
        at = k;
        return true;
      }
    }
    return false;
  }
  // Removes entry `k` of `input` without counting it.
  void Remove(std::size_t input, std::size_t k) {
    std::array<Message, kHistory>& kept = kept_[input];
    for (std::size_t n = k + 1; n < counts_[input]; ++n) kept[n - 1] = kept[n];
    --counts_[input];
  }

  std::array<std::array<Message, kHistory>, kInputs> kept_{};
  std::array<std::size_t, kInputs> counts_{};
  std::uint64_t dropped_ = 0;
  std::uint64_t missing_ = 0;
  std::int64_t tolerance_ns_ = 0;
  std::int64_t center_ns_ = 0;
};

}  // namespace plexus::orientation
