// File: std/pid/controller_parameters.h
//
// What std/Pid and std/FractionalPi share as components: the output limits and anti-windup
// parameters (declared with the same names, defaults and docs, and checked alike) and the
// reading of the loop's inputs at the start of Step(). One copy, so that both controllers mean
// and refuse the same things.
//
// Example (in a controller's constructor and Step()):
//   output_min_(DeclareReal("output_min", controller::OutputMin())),
//   ...
//   StepResult result;
//   const std::optional<controller::LoopInputs> in = controller::ReadLoopInputs(
//       log(), context, reference_, measurement_, feedforward_, command_, result);
//   if (!in) return result;
#pragma once

#include <cmath>
#include <limits>
#include <optional>

#include "plexus/component.h"
#include "plexus/msg/signals.h"
#include "std/common/checks.h"
#include "std/pid/pid_law.h"

namespace plexus::std_blocks::controller {

inline RealParameter OutputMin() {
  return {.default_value = -std::numeric_limits<double>::infinity(),
          .allow_infinite = true,
          .doc = "lower limit of command; unbounded by default"};
}

inline RealParameter OutputMax() {
  return {.default_value = std::numeric_limits<double>::infinity(),
          .allow_infinite = true,
          .doc = "upper limit of command; unbounded by default"};
}

inline EnumParameter<PidLaw::AntiWindup> AntiWindup() {
  return {.choices = {{"clamping", PidLaw::AntiWindup::kClamping},
                      {"back_calculation", PidLaw::AntiWindup::kBackCalculation},
                      {"none", PidLaw::AntiWindup::kNone}},
          .default_value = PidLaw::AntiWindup::kClamping,
          .doc = "how the integrator is kept from winding up while the command saturates"};
}

inline RealParameter BackCalculationGain() {
  return {.default_value = 1.0,
          .min = 0.0,
          .unit = "1/s",
          .doc = "rate at which back_calculation pulls the integrator back to the limit"};
}

// output_min < output_max, and a back_calculation_gain above 0 when back_calculation is chosen;
// a controller that calls its limits otherwise (hand/TrackingControl's pressure_min, ...) passes
// their names.
inline Status CheckSaturation(double output_min, double output_max, PidLaw::AntiWindup anti_windup,
                              double back_calculation_gain, const char* min_name = "output_min",
                              const char* max_name = "output_max") {
  if (Status s = RequireLess(min_name, output_min, max_name, output_max); !s.ok()) {
    return s;
  }
  if (anti_windup == PidLaw::AntiWindup::kBackCalculation && !(back_calculation_gain > 0.0)) {
    return Status::Error(
        "back_calculation_gain must be greater than 0 when anti_windup is "
        "back_calculation (it is " +
        FormatParameterValue(back_calculation_gain) + ")");
  }
  return Status::Ok();
}

struct LoopInputs {
  double reference = 0.0;
  double measurement = 0.0;
  double feedforward = 0.0;  // 0 without a sample
};

// The step's inputs, or nullopt with the step's `result`: kOk after writing the safe command (0)
// while the reference or the measurement has no sample yet (nothing to control against), kError
// (logged) for an input that is not finite (one NaN would stay in the integrator, and a
// fractional law's memory, for the rest of the run) or a time that did not advance.
inline std::optional<LoopInputs> ReadLoopInputs(const Logger& log, const StepContext& context,
                                                const Input<msg::Scalar>& reference,
                                                const Input<msg::Scalar>& measurement,
                                                const Input<msg::Scalar>& feedforward,
                                                Output<msg::Scalar>& command, StepResult& result) {
  result = StepResult::kOk;
  if (!reference.HasValue() || !measurement.HasValue()) {
    command.Write(msg::Scalar{});
    return std::nullopt;
  }
  const LoopInputs in{.reference = reference.Latest().value(),
                      .measurement = measurement.Latest().value(),
                      .feedforward = feedforward.HasValue() ? feedforward.Latest().value() : 0.0};
  if (!std::isfinite(in.reference) || !std::isfinite(in.measurement) ||
      !std::isfinite(in.feedforward)) {
    log.Error("input is not finite: reference %g, measurement %g, feedforward %g", in.reference,
              in.measurement, in.feedforward);
    result = StepResult::kError;
    return std::nullopt;
  }
  if (!CheckTimeAdvanced(log, context)) {
    result = StepResult::kError;
    return std::nullopt;
  }
  return in;
}

}  // namespace plexus::std_blocks::controller
