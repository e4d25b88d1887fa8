// Latency and jitter statistics shared by every benchmark program and bench component, so that
// all of them compute percentiles the same way: samples go into memory reserved before the
// measurement (Add() never allocates), and are sorted once at the end.
//
// Percentiles are nearest-rank: pN is the smallest sample with at least N % of the samples at or
// below it. A summary is written as one line, "<label> key=value ...", which bench/summarize.py
// reads.
#pragma once

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace plexus::bench {

// CLOCK_MONOTONIC in nanoseconds: one clock shared by every process on the machine, so stamps
// taken in two processes can be subtracted.
inline std::int64_t MonotonicNs() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

struct Summary {
  std::uint64_t count = 0;
  std::int64_t min = 0;
  std::int64_t p50 = 0;
  std::int64_t p90 = 0;
  std::int64_t p99 = 0;
  std::int64_t p999 = 0;
  std::int64_t max = 0;
  double mean = 0.0;
};

class LatencyRecorder {
 public:
  // Before the measurement: room for `capacity` samples; later ones are counted, not kept.
  void Reserve(std::size_t capacity) {
    samples_.clear();
    samples_.reserve(capacity);
    overflow_ = 0;
  }
  void Add(std::int64_t ns) {
    if (samples_.size() < samples_.capacity()) {
      samples_.push_back(ns);
    } else {
      ++overflow_;
    }
  }
  std::size_t size() const { return samples_.size(); }
  std::uint64_t overflow() const { return overflow_; }

  // Sorts the samples in place (after the measurement).
  Summary Summarize() {
    Summary summary;
    if (samples_.empty()) return summary;
    std::sort(samples_.begin(), samples_.end());
    const std::size_t n = samples_.size();
    auto rank = [&](double fraction) {
      std::size_t index = static_cast<std::size_t>(std::ceil(fraction * static_cast<double>(n)));
      index = std::clamp<std::size_t>(index, 1, n) - 1;
      return samples_[index];
    };
    double sum = 0.0;
    for (std::int64_t sample : samples_) sum += static_cast<double>(sample);
    summary.count = n;
    summary.min = samples_.front();
    summary.p50 = rank(0.50);
    summary.p90 = rank(0.90);
    summary.p99 = rank(0.99);
    summary.p999 = rank(0.999);
    summary.max = samples_.back();
    summary.mean = sum / static_cast<double>(n);
    return summary;
  }

 private:
  std::vector<std::int64_t> samples_;
  std::uint64_t overflow_ = 0;
};

// "<label> count=... min_ns=... p50_ns=... p90_ns=... p99_ns=... p999_ns=... max_ns=...
// mean_ns=...<extra>" where `extra` is appended as is (" key=value ...").
inline std::string FormatSummary(const std::string& label, const Summary& s,
                                 const std::string& extra = "") {
  char text[512];
  std::snprintf(text, sizeof text,
                "%s count=%llu min_ns=%lld p50_ns=%lld p90_ns=%lld p99_ns=%lld p999_ns=%lld "
                "max_ns=%lld mean_ns=%.1f",
                label.c_str(), static_cast<unsigned long long>(s.count),
                static_cast<long long>(s.min), static_cast<long long>(s.p50),
                static_cast<long long>(s.p90), static_cast<long long>(s.p99),
                static_cast<long long>(s.p999), static_cast<long long>(s.max), s.mean);
  return std::string(text) + extra;
}

// Appends lines to `path` ("-" or empty: stdout); false when the file cannot be opened.
inline bool AppendLines(const std::string& path, const std::vector<std::string>& lines) {
  std::FILE* file = path.empty() || path == "-" ? stdout : std::fopen(path.c_str(), "a");
  if (file == nullptr) return false;
  for (const std::string& line : lines) std::fprintf(file, "%s\n", line.c_str());
  if (file == stdout) {
    std::fflush(file);
  } else {
    std::fclose(file);
  }
  return true;
}

}  // namespace plexus::bench
