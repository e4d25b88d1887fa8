// File: orientation/estimator_component/stamp_matcher.h
//
// Pairs the samples of several inputs by their stamps, for a component that takes one sample of
// each per update (orientation/FingerMekf: a finger's three IMUs; hand/JointAngles: eleven
// estimates). In one graph the inputs of a tick come together; over DDS each topic's sample may
// arrive in a tick of its own and in any order, so each input's newest few samples are kept until
// every input has one of the same stamp. Fixed storage: nothing allocates.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace plexus::orientation {

template <typename Message, std::size_t kInputs, std::size_t kHistory = 4>
class StampMatcher {
 public:
  void Clear() {
    counts_ = {};
    dropped_ = 0;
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

  // The oldest stamp every input holds a sample of: those samples into `matched` (input order),
  // true. Each input's samples older than it go (dropped): nothing can pair them any more once a
  // later stamp is complete. False when no stamp is complete yet.
  bool Pop(std::array<Message, kInputs>& matched) {
    for (std::size_t k = 0; k < counts_[0]; ++k) {
      const std::uint64_t stamp = kept_[0][k].header().stamp_ns();
      std::array<std::size_t, kInputs> at{};
      bool complete = true;
      for (std::size_t input = 0; input < kInputs && complete; ++input) {
        complete = Find(input, stamp, at[input]);
      }
      if (!complete) continue;
      for (std::size_t input = 0; input < kInputs; ++input) {
        matched[input] = kept_[input][at[input]];
        // The match and everything before it leave; only those before it are drops.
        dropped_ += at[input];
        for (std::size_t n = 0; n <= at[input]; ++n) Remove(input, 0);
      }
      return true;
    }
    return false;
  }

  // Samples that left unmatched since Clear().
  std::uint64_t dropped() const { return dropped_; }

 private:
  bool Find(std::size_t input, std::uint64_t stamp, std::size_t& at) const {
    for (std::size_t k = 0; k < counts_[input]; ++k) {
      if (kept_[input][k].header().stamp_ns() == stamp) {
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
};

}  // namespace plexus::orientation
