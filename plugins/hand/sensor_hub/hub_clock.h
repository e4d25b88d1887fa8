// File: hand/sensor_hub/hub_clock.h
//
// The hub's clock (hub_time_us, a 64-bit microsecond count from its boot) mapped to the host's
// (steady clock, ns), from the arrival time of each frame. Each arrival is the frame's hub time
// mapped, plus a transport delay that is never negative and often larger than its minimum (USB
// polling, a busy host, a frame held up in a queue). So the map is fitted to the least-delayed
// frames only: hub time is cut into buckets (1 s), each keeps the frame of least apparent offset
// (arrival - hub time), and a least-squares line through the last complete buckets' minima (15
// s) gives
// the offset and its drift (the hub's resonator against the host's clock, up to max_drift). A
// delayed frame is never a bucket's minimum while the bucket holds an undelayed one, so it
// moves nothing. The stamps keep the link's least delay, which one-way timing cannot see.
//
// A hub that resets starts its clock at 0 again: hub time going backwards (or further forwards
// than the host's elapsed time allows) restarts the map, as Restart() does when the driver
// learns of a reset another way (the sequence restarting).
//
// Example:
//   HubClock clock;
//   const HubClock::Mapping at = clock.Observe(frame.hub_time_us, arrival_ns);
//   sample_stamp_ns = at.host_ns + entry.dt_us * 1000;   // at.restarted: count a reset
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace plexus::hand::hub {

class HubClock {
 public:
  struct Settings {
    double bucket_s = 1.0;     // hub time per bucket
    std::size_t buckets = 16;  // fitted over this many (at most kMaxBuckets), the current one too
    double max_drift = 0.01;   // |rate - 1| believed at most (a ceramic resonator: 0.5 %)
  };
  static constexpr std::size_t kMaxBuckets = 64;

  struct Mapping {
    std::int64_t host_ns = 0;  // the frame's hub time on the host's clock, never after arrival
    bool restarted = false;    // this frame started a new map (the first, or after a reset)
  };

  HubClock() = default;
  explicit HubClock(const Settings& settings);

  // Takes a frame stamped `hub_us` that arrived at `arrival_ns` and maps its hub time.
  Mapping Observe(std::uint64_t hub_us, std::int64_t arrival_ns);
  // The map's host time of `hub_us` (before any Observe: hub_us in ns).
  std::int64_t ToHost(std::uint64_t hub_us) const;
  // The fitted drift: host seconds per hub second, minus 1.
  double drift() const { return slope_ns_per_s_ * 1e-9; }
  // Forgets the map: the next frame starts a new one.
  void Restart();

 private:
  struct Point {
    std::uint64_t hub_us = 0;
    std::int64_t offset_ns = 0;  // arrival_ns - hub_us * 1000
  };
  void Fit();

  Settings settings_;
  std::uint64_t bucket_us_ = 1000000;
  bool started_ = false;
  std::uint64_t last_hub_us_ = 0;
  std::int64_t last_arrival_ns_ = 0;
  std::array<Point, kMaxBuckets> minima_{};  // a ring; minima_[head_] is the current bucket's
  std::size_t head_ = 0;
  std::size_t count_ = 0;  // buckets held, the current one too
  std::uint64_t current_bucket_ = 0;
  // The fitted line: offset(hub_us) = intercept_ns_ + slope * (hub_us - origin_us_) / 1e6.
  std::uint64_t origin_us_ = 0;
  double intercept_ns_ = 0.0;
  double slope_ns_per_s_ = 0.0;
};

}  // namespace plexus::hand::hub
