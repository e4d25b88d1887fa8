// File: common/serial/reading_queue.h
//
// Readings on their way from a driver's link thread to its Step(): a fixed ring, one producer
// and one consumer, lock-free; Push() and Drain() allocate nothing. A full queue (Step() not
// running) drops the new reading and counts it.
//
// Example:
//   ReadingQueue<Reading, 256> queue_;                    // a member
//   if (!queue_.Push(reading) && queue_.dropped() == 1) log().Error("queue full ...");
//   queue_.Drain([&](const Reading& reading) { ... });    // Step()
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

namespace plexus::serial {

template <typename T, std::size_t kSize>
class ReadingQueue {
 public:
  static constexpr std::size_t kCapacity = kSize;

  // Empty, nothing dropped; only while neither side runs.
  void Reset() {
    head_ = 0;
    tail_ = 0;
    dropped_ = 0;
  }
  // The producer: false when the queue is full and `value` was dropped.
  bool Push(const T& value) {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - head_.load(std::memory_order_acquire) >= kSize) {
      dropped_.store(dropped_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
      return false;
    }
    slots_[tail % kSize] = value;
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }
  // Readings dropped since Reset(), as the producer counted them.
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  // The consumer: `each(value)` for every reading queued so far, oldest first.
  template <typename F>
  void Drain(F&& each) {
    std::uint64_t head = head_.load(std::memory_order_relaxed);
    const std::uint64_t tail = tail_.load(std::memory_order_acquire);
    for (; head != tail; ++head) each(static_cast<const T&>(slots_[head % kSize]));
    head_.store(head, std::memory_order_release);
  }

 private:
  std::array<T, kSize> slots_{};
  alignas(64) std::atomic<std::uint64_t> head_{0};  // next to take (consumer)
  alignas(64) std::atomic<std::uint64_t> tail_{0};  // next to fill (producer)
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace plexus::serial
