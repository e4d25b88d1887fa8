// The components of the soak test (bench/soak.sh):
//   bench/SeqSource   periodic; writes a Sample64 per step (the output numbers them: header.seq)
//   bench/SeqChecker  input-triggered, one per topic; counts samples, sequence gaps (header.seq
//                     numbers the writer's samples), reorderings and stalls (no sample for longer
//                     than stall_ms between two samples); appends a summary line at deactivation.
//                     Received samples enter a topic one per tick, so it sees every one.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "plexus/bench/bench.h"
#include "plexus/component.h"

namespace plexus::bench {

class SeqSource final : public Component {
 public:
  SeqSource();
  StepResult Step(const StepContext& context) override;

 private:
  Output<Sample64>& out_;
  std::uint64_t count_ = 0;
};

class SeqChecker final : public Component {
 public:
  SeqChecker();
  Status Configure(const ConfigureContext& context) override;
  Status Activate() override;
  StepResult Step(const StepContext& context) override;
  void Deactivate() override;

 private:
  const double& stall_ms_;
  const std::string& output_;
  Input<Sample64>& in_;
  std::string output_path_;
  std::uint64_t received_ = 0;
  std::uint64_t first_seq_ = 0;
  std::uint64_t last_seq_ = 0;
  std::uint64_t gaps_ = 0;       // sequence numbers never seen, between two that were
  std::uint64_t reordered_ = 0;  // a sequence number at or below one already seen
  std::uint64_t stalls_ = 0;     // inter-arrival times above stall_ms
  TimeNs last_arrival_ns_ = 0;
  TimeNs max_interarrival_ns_ = 0;
};

}  // namespace plexus::bench
