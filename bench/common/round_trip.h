// Round-trip bookkeeping of the ping-pong benchmark, shared by bench/RoundTripStats (Plexus) and
// bench/raw/raw_pingpong.cpp (raw Fast DDS) so that both count the same way: the first `warmup`
// pongs received are ignored (whenever discovery completes), the next `count` are measured, later
// ones ignored. A pong carries its ping's number and two CLOCK_MONOTONIC stamps: origin (just
// before the ping's write) and echo (just before the pong's write); `now` is taken where the pong
// is consumed. Lost = pings numbered within the measured span whose pong never came; span_ns =
// from the first measured pong's `now` to the last's, so that measured / span is the delivered
// rate.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/latency_stats.h"

namespace plexus::bench {

class RoundTripRecorder {
 public:
  // Before the measurement; allocates.
  void Reserve(std::uint64_t warmup, std::uint64_t count) {
    warmup_ = warmup;
    count_ = count;
    seen_ = measured_ = first_seq_ = last_seq_ = highest_seq_ = out_of_order_ = 0;
    first_ns_ = last_ns_ = 0;
    round_trip_.Reserve(count);
    a_to_b_.Reserve(count);
    b_to_a_.Reserve(count);
  }

  // Never allocates.
  void Take(std::uint64_t seq, std::int64_t origin_ns, std::int64_t echo_ns, std::int64_t now_ns) {
    if (seq <= highest_seq_) ++out_of_order_;
    if (seq > highest_seq_) highest_seq_ = seq;
    if (++seen_ <= warmup_ || measured_ >= count_) return;
    if (measured_++ == 0) {
      first_seq_ = seq;
      first_ns_ = now_ns;
    }
    last_seq_ = seq;
    last_ns_ = now_ns;
    round_trip_.Add(now_ns - origin_ns);
    a_to_b_.Add(echo_ns - origin_ns);
    b_to_a_.Add(now_ns - echo_ns);
  }

  bool done() const { return measured_ >= count_; }

  // After the measurement: "<label>.rtt ...", "<label>.a_to_b ...", "<label>.b_to_a ...".
  std::vector<std::string> Summarize(const std::string& label, const std::string& extra = "") {
    const std::uint64_t span = measured_ == 0 ? 0 : last_seq_ - first_seq_ + 1;
    const std::string counts = " warmup=" + std::to_string(warmup_) +
                               " wanted=" + std::to_string(count_) +
                               " seen=" + std::to_string(seen_) +
                               " lost=" + std::to_string(span > measured_ ? span - measured_ : 0) +
                               " out_of_order=" + std::to_string(out_of_order_) +
                               " span_ns=" + std::to_string(last_ns_ - first_ns_) + extra;
    return {FormatSummary(label + ".rtt", round_trip_.Summarize(), counts),
            FormatSummary(label + ".a_to_b", a_to_b_.Summarize()),
            FormatSummary(label + ".b_to_a", b_to_a_.Summarize())};
  }

 private:
  std::uint64_t warmup_ = 0;
  std::uint64_t count_ = 0;
  std::uint64_t seen_ = 0;
  std::uint64_t measured_ = 0;
  std::uint64_t first_seq_ = 0;
  std::uint64_t last_seq_ = 0;
  std::uint64_t highest_seq_ = 0;
  std::uint64_t out_of_order_ = 0;
  std::int64_t first_ns_ = 0;
  std::int64_t last_ns_ = 0;
  LatencyRecorder round_trip_;
  LatencyRecorder a_to_b_;
  LatencyRecorder b_to_a_;
};

}  // namespace plexus::bench
