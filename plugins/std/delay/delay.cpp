#include "std/delay/delay.h"

namespace plexus::std_blocks {

Delay::Delay()
    : initial_output_(DeclareReal(
          "initial_output",
          {.default_value = 0.0, .doc = "y on the first step, and until u has a sample"})),
      u_(DeclareInput<msg::Scalar>("u", {.doc = "signal to delay", .direct_feedthrough = false})),
      y_(DeclareOutput<msg::Scalar>("y", {.doc = "u as of the previous step"})) {
  SetPeriodicTrigger(kDefaultRateHz);
}

Status Delay::Activate() {
  state_ = State{};
  state_.u.Reset(initial_output_);
  return Status::Ok();
}

StepResult Delay::Step(const StepContext& context) {
  const double previous = state_.u.Advance(u_, context.now_ns);
  msg::Scalar y;
  y.value(state_.started ? previous : initial_output_);
  state_.started = true;
  y_.Write(y);
  return StepResult::kOk;
}

}  // namespace plexus::std_blocks
