// Rate, bandwidth and delay of a topic over a sliding window of the last N samples, as
// `ros2 topic hz --window N`, `ros2 topic bw` and `ros2 topic delay` report them; `plexus topic
// hz/bw/delay` feed them from their listeners and print Format*() once a second.
//
// Times are nanoseconds; receive times from a monotonic clock, so they never decrease. Each window
// allocates its ring once, at construction: Add() never allocates, so a listener can call it on
// every sample. Reports are computed from the ring on demand (two passes, numerically stable).
// Spreads are over the window: mean, min, max and the population standard deviation.
//
// What cannot be measured is nullopt, never 0: a rate needs two samples (one period), a delay or a
// message size needs one.
//
// Example:
//   RateWindow window(100);
//   for (std::int64_t t = 0; t <= 99'000'000; t += 1'000'000) window.Add(t);
//   FormatRate(window.Report())
//     // "average rate: 1000.00 Hz\n\tmin: 0.001 s max: 0.001 s std dev: 0 s window: 100"
//   Metrics(window.Report()).at("rate")  // 1000, for --expect rate>=950 (monitor/expectation.h)
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "monitor/expectation.h"

namespace plexus::monitor {

// The last `capacity` values pushed, oldest first.
template <typename T>
class WindowRing {
 public:
  explicit WindowRing(std::size_t capacity) : values_(capacity) {}

  void Push(const T& value) {
    values_[(oldest_ + size_) % values_.size()] = value;
    if (size_ < values_.size()) {
      ++size_;
    } else {
      oldest_ = (oldest_ + 1) % values_.size();
    }
  }
  std::size_t size() const { return size_; }
  const T& operator[](std::size_t index) const {  // 0 is the oldest
    return values_[(oldest_ + index) % values_.size()];
  }

 private:
  std::vector<T> values_;
  std::size_t oldest_ = 0;
  std::size_t size_ = 0;
};

struct Spread {
  double mean = 0.0;
  double min = 0.0;
  double max = 0.0;
  double std_dev = 0.0;  // population: sqrt(mean of squared deviations)
};

inline constexpr std::size_t kDefaultWindow = 10000;

struct RateReport {
  std::uint64_t total_samples = 0;
  std::size_t window_samples = 0;
  std::optional<Spread> period_s;  // of the periods between samples of the window: needs two
  std::optional<double> rate_hz;   // 1 / period mean: also needs the samples not all at one time
};

class RateWindow {
 public:
  // `window` samples (at least 2: one period).
  explicit RateWindow(std::size_t window = kDefaultWindow);
  void Add(std::int64_t receive_ns);
  RateReport Report() const;

 private:
  WindowRing<std::int64_t> receive_ns_;
  std::uint64_t total_samples_ = 0;
};

struct BandwidthReport {
  std::uint64_t total_samples = 0;
  std::uint64_t total_bytes = 0;
  std::size_t window_samples = 0;
  // The bytes after the oldest sample of the window over the time since it (the oldest sample only
  // opens the window: N samples span N - 1 intervals); needs two samples at different times.
  std::optional<double> bytes_per_s;
  std::optional<Spread> size_bytes;  // of the messages of the window: needs one
};

class BandwidthWindow {
 public:
  explicit BandwidthWindow(std::size_t window = kDefaultWindow);  // at least 2
  void Add(std::int64_t receive_ns, std::size_t bytes);
  BandwidthReport Report() const;

 private:
  struct Sample {
    std::int64_t receive_ns = 0;
    std::size_t bytes = 0;
  };
  WindowRing<Sample> samples_;
  std::uint64_t total_samples_ = 0;
  std::uint64_t total_bytes_ = 0;
};

struct DelayReport {
  std::uint64_t total_samples = 0;
  std::size_t window_samples = 0;
  std::optional<Spread> delay_s;  // receipt - stamp; negative when the clocks disagree
};

class DelayWindow {
 public:
  explicit DelayWindow(std::size_t window = kDefaultWindow);  // at least 1
  void Add(std::int64_t stamp_ns, std::int64_t receipt_ns);
  DelayReport Report() const;

 private:
  WindowRing<std::int64_t> delay_ns_;
  std::uint64_t total_samples_ = 0;
};

// ros2-like text, two lines (the second indented with a tab):
//   average rate: 99.87 Hz\n\tmin: 0.0098 s max: 0.0102 s std dev: 0.00011 s window: 100
//   average rate: not measurable (1 sample, at least 2 needed)
//   1.95 KB/s from 100 messages\n\tMessage size mean: 20 B min: 20 B max: 20 B
//   average delay: 0.0012 s\n\tmin: 0.001 s max: 0.0015 s std dev: 0.0001 s window: 10
std::string FormatRate(const RateReport& report);
std::string FormatBandwidth(const BandwidthReport& report);
std::string FormatDelay(const DelayReport& report);
// 1000-based, as ros2: "20 B", "1.95 KB", "12.5 MB".
std::string FormatBytes(double bytes);

// The measured metrics for --expect, named as in *MetricSpecs(); what is not measurable is left
// out (so that its expectation fails).
std::map<std::string, double> Metrics(const RateReport& report);
std::map<std::string, double> Metrics(const BandwidthReport& report);
std::map<std::string, double> Metrics(const DelayReport& report);

// samples, rate, period_mean, period_min, period_max, period_std
const std::vector<MetricSpec>& RateMetricSpecs();
// samples, bandwidth, bytes, size_mean, size_min, size_max
const std::vector<MetricSpec>& BandwidthMetricSpecs();
// samples, delay_mean, delay_min, delay_max, delay_std
const std::vector<MetricSpec>& DelayMetricSpecs();

}  // namespace plexus::monitor
