#include "std/pid/pid_law.h"

#include <algorithm>

namespace plexus::std_blocks {

PidLaw::PidLaw() : PidLaw(Options{}) {}
PidLaw::PidLaw(const Options& options) : options_(options) {}

void PidLaw::Reset() {
  state_ = State{};
  terms_ = Terms{};
}

double PidLaw::Step(double reference, double measurement, double dt, const Gains& gains,
                    double feedforward) {
  const double error = reference - measurement;
  const double signal = options_.derivative_on == DerivativeOn::kError ? error : -measurement;
  terms_.proportional = gains.kp * error;
  terms_.derivative = gains.kd * FilteredDerivative(signal, dt);
  terms_.feedforward = feedforward;
  const double rest_of_output = terms_.proportional + terms_.derivative + feedforward;
  state_.integral = LimitedIntegral(options_, state_.integral,
                                    state_.integral + gains.ki * error * dt, rest_of_output, dt);
  terms_.integral = state_.integral;
  terms_.unsaturated = rest_of_output + state_.integral;
  terms_.command = std::clamp(terms_.unsaturated, options_.limits.min, options_.limits.max);
  return terms_.command;
}

double PidLaw::FilteredDerivative(double signal, double dt) {
  if (state_.has_previous) {
    const double tf = options_.derivative_filter_time_constant;
    state_.derivative = (tf * state_.derivative + signal - state_.previous_signal) / (tf + dt);
  }
  state_.previous_signal = signal;
  state_.has_previous = true;
  return state_.derivative;
}

double PidLaw::LimitedIntegral(const Options& options, double previous, double candidate,
                               double rest_of_output, double dt) {
  const double unsaturated = rest_of_output + candidate;
  const Limits& limits = options.limits;
  // How far the output would lie beyond the limit it crosses; 0 inside the limits.
  const double excess = unsaturated > limits.max   ? unsaturated - limits.max
                        : unsaturated < limits.min ? unsaturated - limits.min
                                                   : 0.0;
  if (excess == 0.0) return candidate;
  switch (options.anti_windup) {
    case AntiWindup::kNone:
      return candidate;
    case AntiWindup::kClamping:
      // Integrating deeper into the limit is what winds up; integrating back out is allowed.
      return (candidate - previous) * excess > 0.0 ? previous : candidate;
    case AntiWindup::kBackCalculation: {
      // Backward Euler of dI/dt = ki e + kt (u - v) with v = rest + I solved for I_n in closed
      // form: stable for any kt dt, where the explicit update overshoots the limit once
      // kt dt > 1 and diverges beyond 2.
      const double tracking = options.back_calculation_gain * dt;
      return candidate - tracking / (1.0 + tracking) * excess;
    }
  }
  return candidate;
}

}  // namespace plexus::std_blocks
