#include "std/first_order_plant/first_order_plant.h"

#include <cmath>

#include "std/common/checks.h"

namespace plexus::std_blocks {

FirstOrderPlant::FirstOrderPlant()
    : gain_(DeclareReal("gain",
                        {.default_value = 1.0, .doc = "steady-state output per unit of input"})),
      time_constant_(
          DeclareReal("time_constant", {.default_value = 1.0,
                                        .min = 1e-9,
                                        .unit = "s",
                                        .doc = "time to reach 63 % of a step's final value"})),
      initial_output_(
          DeclareReal("initial_output", {.default_value = 0.0, .doc = "y at activation"})),
      u_(DeclareInput<msg::Scalar>(
          "u", {.doc = "input, held over each step interval", .direct_feedthrough = false})),
      y_(DeclareOutput<msg::Scalar>("y", {.doc = "output after integrating to this step"})) {
  SetPeriodicTrigger(kDefaultRateHz);
}

Status FirstOrderPlant::Activate() {
  state_ = State{.y = initial_output_};
  // No input before the first sample means no actuation.
  state_.u.Reset(0.0);
  return Status::Ok();
}

StepResult FirstOrderPlant::Step(const StepContext& context) {
  const double u = state_.u.Advance(u_, context.now_ns);
  if (state_.started) {
    if (!CheckTimeAdvanced(log(), context)) return StepResult::kError;
    // Exact for u constant over the interval: y(t + dt) = K u + (y(t) - K u) exp(-dt / tau).
    // -expm1(-x) is 1 - exp(-x) without the cancellation that loses digits when dt << tau.
    const double fraction = -std::expm1(-NsToSeconds(context.dt_ns) / time_constant_);
    state_.y += fraction * (gain_ * u - state_.y);
  }
  state_.started = true;
  msg::Scalar y;
  y.value(state_.y);
  y_.Write(y);
  return StepResult::kOk;
}

}  // namespace plexus::std_blocks
