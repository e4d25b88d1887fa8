#include "std/fractional_pi/fractional_pi_law.h"

#include <algorithm>

namespace plexus::std_blocks {
namespace {

std::variant<GrunwaldLetnikov, Oustaloup> MakeDerivative(const FractionalPiLaw::Options& options) {
  const double mu = 1.0 - options.lambda;
  if (options.discretisation == FractionalPiLaw::Discretisation::kOustaloup) {
    return Oustaloup(mu, options.band, options.oustaloup_order);
  }
  return GrunwaldLetnikov(mu, options.memory);
}

}  // namespace

FractionalPiLaw::FractionalPiLaw(const Options& options)
    : options_(options),
      saturation_{.limits = options.limits,
                  .anti_windup = options.anti_windup,
                  .back_calculation_gain = options.back_calculation_gain},
      derivative_(MakeDerivative(options)) {}

void FractionalPiLaw::SetPeriod(double period) {
  std::visit([period](auto& derivative) { derivative.SetPeriod(period); }, derivative_);
  Reset();
}

void FractionalPiLaw::Reset() {
  std::visit([](auto& derivative) { derivative.Reset(); }, derivative_);
  integral_ = 0.0;
  started_ = false;
  terms_ = Terms{};
}

double FractionalPiLaw::Step(double reference, double measurement, double dt, double feedforward) {
  const double error = reference - measurement;
  const double rate =
      options_.ki *
      std::visit([error](auto& derivative) { return derivative.Step(error); }, derivative_);
  terms_.proportional = options_.kp * error;
  terms_.feedforward = feedforward;
  const double rest_of_output = terms_.proportional + feedforward;
  if (!started_ && options_.bumpless_start) {
    // Whatever the error at activation, the command continues from the feedforward (what the
    // actuator had: the safe value 0 without one) instead of jumping by kp e_0.
    integral_ = -terms_.proportional;
  } else {
    integral_ =
        PidLaw::LimitedIntegral(saturation_, integral_, integral_ + rate * dt, rest_of_output, dt);
  }
  started_ = true;
  terms_.integral = integral_;
  terms_.unsaturated = rest_of_output + integral_;
  terms_.command = std::clamp(terms_.unsaturated, options_.limits.min, options_.limits.max);
  return terms_.command;
}

}  // namespace plexus::std_blocks
