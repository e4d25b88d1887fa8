// File: std/delay/delay.h
//
// std/Delay: the one-step delay z^-1, y_k = u_{k-1}. Its input does not feed through, so it is
// the explicit delay a feedback loop of feedthrough components needs. README.md has the details.
#pragma once

#include "plexus/component.h"
#include "plexus/msg/signals.h"
#include "std/common/one_step_hold.h"

namespace plexus::std_blocks {

class Delay final : public Component {
 public:
  static constexpr double kDefaultRateHz = 100.0;

  Delay();

  Status Activate() override;
  StepResult Step(const StepContext& context) override;

 private:
  struct State {
    OneStepHold u;
    // The first step after activation writes initial_output: this run has no previous step.
    bool started = false;
  };

  const double& initial_output_;
  Input<msg::Scalar>& u_;
  Output<msg::Scalar>& y_;

  State state_;
};

}  // namespace plexus::std_blocks
