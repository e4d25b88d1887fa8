// File: std/first_order_plant/first_order_plant.h
//
// std/FirstOrderPlant: the first-order lag tau dy/dt = gain u - y, integrated exactly for an input
// held constant over each measured step interval. Its input does not feed through (the output
// at step k depends on u up to step k-1 only), so it closes a feedback loop without a delay.
// README.md gives the equations, parameters and failure modes.
#pragma once

#include "plexus/component.h"
#include "plexus/msg/signals.h"
#include "std/common/one_step_hold.h"

namespace plexus::std_blocks {

class FirstOrderPlant final : public Component {
 public:
  static constexpr double kDefaultRateHz = 1000.0;

  FirstOrderPlant();

  Status Activate() override;
  StepResult Step(const StepContext& context) override;

 private:
  struct State {
    double y = 0.0;
    // u over the interval that ends at this step: the value it had before this tick.
    OneStepHold u;
    // The first step after activation writes initial_output: it ends no interval of this run.
    bool started = false;
  };

  const double& gain_;
  const double& time_constant_;
  const double& initial_output_;
  Input<msg::Scalar>& u_;
  Output<msg::Scalar>& y_;

  State state_;
};

}  // namespace plexus::std_blocks
