// File: std/common/one_step_hold.h
//
// The value a Scalar input had before the current tick, for components whose input does not feed
// through to their output in the same tick (std/Delay, std/FirstOrderPlant): their output at step
// k may depend on the input only up to step k-1, which is what lets them close a feedback loop.
//
// The graph does not order such a component and the writer of its input within a tick (that is
// the point of declaring the input non-feedthrough), so either may run first:
//   - writer after this component: the newest sample was written in an earlier tick and is the
//     value wanted;
//   - writer before this component: the newest sample is this tick's, and the value wanted is the
//     one that was newest at this component's previous step.
// Reading "the newest sample" or "what was newest at my previous step" alone would give a delay of
// zero steps in one order and of two in the other.
//
// Example (in Step()):
//   const double u = hold_.Advance(u_, context.now_ns);
#pragma once

#include "plexus/msg/signals.h"
#include "plexus/ports.h"
#include "plexus/time.h"

namespace plexus::std_blocks {

class OneStepHold {
 public:
  // `initial` is returned until the input has received a sample before the current tick.
  void Reset(double initial) { newest_at_previous_step_ = initial; }

  // Call once per step, with the step's graph time. Real-time safe.
  double Advance(const Input<msg::Scalar>& input, TimeNs now_ns) {
    if (!input.HasValue()) return newest_at_previous_step_;
    const double newest = input.Latest().value();
    const double before_this_tick =
        input.LatestTimeNs() < now_ns ? newest : newest_at_previous_step_;
    newest_at_previous_step_ = newest;
    return before_this_tick;
  }

 private:
  double newest_at_previous_step_ = 0.0;
};

}  // namespace plexus::std_blocks
