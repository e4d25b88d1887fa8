// File: std/signal_source/signal_source.h
//
// std/SignalSource: a deterministic test signal (step, ramp, sine, square or linear chirp) on
// output "y", a function of the time since the component's first step after activation. README.md
// gives the equations, parameters and units.
#pragma once

#include <optional>
#include <string>

#include "plexus/component.h"
#include "plexus/msg/signals.h"

namespace plexus::std_blocks {

class SignalSource final : public Component {
 public:
  enum class Waveform { kStep, kRamp, kSine, kSquare, kChirp };
  static constexpr double kDefaultRateHz = 100.0;

  SignalSource();

  Status Configure(const ConfigureContext& context) override;
  Status Activate() override;
  StepResult Step(const StepContext& context) override;

 private:
  // The signal `elapsed_ns` after the first step.
  double ValueAt(TimeNs elapsed_ns) const;
  // Cycles the waveform has completed at `t`, not counting the phase parameter.
  double CyclesAt(double t) const;

  const Waveform& waveform_;
  const double& amplitude_;
  const double& offset_;
  const double& frequency_;
  const double& phase_;
  const double& start_time_;
  const double& chirp_end_frequency_;
  const double& chirp_duration_;
  const double& ramp_duration_;
  Output<msg::Scalar>& y_;

  // start_time in ns, so that a step lands exactly on the sample at that time.
  TimeNs step_time_ns_ = 0;
  // start_time + ramp_duration in ns: from that sample on the ramp holds offset + amplitude.
  TimeNs ramp_end_ns_ = 0;
  // Graph time of the first step since activation, the waveform's t = 0: the graph clock of a
  // real-time run is CLOCK_MONOTONIC, whose zero means nothing to a step's start_time.
  std::optional<TimeNs> start_ns_;
};

}  // namespace plexus::std_blocks
