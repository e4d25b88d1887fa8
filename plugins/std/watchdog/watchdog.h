// File: std/watchdog/watchdog.h
//
// std/Watchdog: an interlock. Its `tripped` output turns true when a topic bound to `alive` has
// had no sample for `timeout` seconds of graph time (a silent sensor) or a topic bound to `trip`
// has any sample at all (a fault topic, such as canopen/Cia402Drive's `faults`), and stays true
// until a rising edge on `reset` finds every `alive` topic fresh again. Bound to the `quick_stop`
// input of drives, it stops them all when one of them faults or the sensor a loop closes on goes
// quiet. README.md gives ports, parameters and failure modes.
#pragma once

#include <cstdint>

#include "plexus/component.h"
#include "plexus/msg/signals.h"

namespace plexus::std_blocks {

class Watchdog final : public Component {
 public:
  static constexpr double kDefaultRateHz = 100.0;

  Watchdog();

  Status Configure(const ConfigureContext& context) override;
  Status Activate() override;
  StepResult Step(const StepContext& context) override;

  const Output<msg::Flag>& tripped() const { return tripped_; }

 private:
  // The first `alive` topic silent for longer than the timeout at `now`, or nullptr.
  const AnyInput* SilentInput(TimeNs now) const;
  void Trip();

  const double& timeout_;
  const double& startup_grace_;
  AnyInputs& alive_;
  AnyInputs& trip_;
  Input<msg::Flag>& reset_;
  Output<msg::Flag>& tripped_;

  TimeNs timeout_ns_ = 0;
  TimeNs grace_ns_ = 0;
  bool started_ = false;
  TimeNs started_at_ = 0;  // graph time of the first step: the silence of an input never heard
  bool is_tripped_ = false;
  bool reset_level_ = false;
  std::uint64_t trips_ = 0;
};

}  // namespace plexus::std_blocks
