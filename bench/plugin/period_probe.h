// bench/PeriodProbe (docs/performance.md, item f): a periodic component that records when it
// runs. Jitter is |actual interval - nominal period|, with the interval taken two ways:
//   step  CLOCK_MONOTONIC read at entry to Step() (what a control law experiences; the bare
//         clock_nanosleep loop in bench/raw/bare_loop.cpp reads the clock at the same point)
//   tick  StepContext::now_ns, the time the executor read right after waking up
#pragma once

#include <cstdint>
#include <string>

#include "common/latency_stats.h"
#include "plexus/component.h"

namespace plexus::bench {

class PeriodProbe final : public Component {
 public:
  PeriodProbe();
  Status Configure(const ConfigureContext& context) override;
  Status Activate() override;
  StepResult Step(const StepContext& context) override;
  void Deactivate() override;

 private:
  const std::int64_t& warmup_;
  const std::int64_t& capacity_;
  const std::string& output_;
  const std::string& label_;
  std::string output_path_;
  LatencyRecorder step_jitter_;
  LatencyRecorder tick_jitter_;
  std::int64_t previous_step_ns_ = 0;
  TimeNs previous_tick_ns_ = 0;
  std::int64_t period_ns_ = 0;
};

}  // namespace plexus::bench
