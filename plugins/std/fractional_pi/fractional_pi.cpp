#include "std/fractional_pi/fractional_pi.h"

#include <cmath>
#include <numbers>

#include "std/common/checks.h"
#include "std/pid/controller_parameters.h"

namespace plexus::std_blocks {

FractionalPi::FractionalPi()
    : kp_(DeclareReal("kp", {.default_value = 1.0,
                             .min = 0.0,
                             .doc = "proportional gain, command per unit of error"})),
      ki_(DeclareReal("ki", {.default_value = 0.0,
                             .min = 0.0,
                             .unit = "1/s^lambda",
                             .doc = "gain of the fractional integral ki s^-lambda"})),
      lambda_(DeclareReal("lambda", {.default_value = 1.0,
                                     .min = 0.0,
                                     .max = 2.0,
                                     .doc = "order of the integral, 0 < lambda < 2 (the "
                                            "exponent s^-lambda; 1: an ordinary PI)"})),
      discretisation_(DeclareEnum<FractionalPiLaw::Discretisation>(
          "discretisation",
          {.choices = {{"grunwald_letnikov", FractionalPiLaw::Discretisation::kGrunwaldLetnikov},
                       {"oustaloup", FractionalPiLaw::Discretisation::kOustaloup}},
           .default_value = FractionalPiLaw::Discretisation::kGrunwaldLetnikov,
           .doc = "how s^(1 - lambda) is approximated: Grünwald-Letnikov sum over memory "
                  "samples, or Oustaloup's filter over a band"})),
      memory_(DeclareInteger(
          "memory", {.default_value = static_cast<std::int64_t>(FractionalPiLaw::kDefaultMemory),
                     .min = 1,
                     .max = 1'000'000,
                     .unit = "samples",
                     .doc = "grunwald_letnikov: past samples in the sum (400: the "
                            "measured choice, README.md)"})),
      oustaloup_low_frequency_(DeclareReal("oustaloup_low_frequency",
                                           {.default_value = FractionalPiLaw::kDefaultBand.low,
                                            .min = 0.0,
                                            .unit = "rad/s",
                                            .doc = "oustaloup: lower end of the band"})),
      oustaloup_high_frequency_(DeclareReal(
          "oustaloup_high_frequency",
          {.default_value = FractionalPiLaw::kDefaultBand.high,
           .min = 0.0,
           .unit = "rad/s",
           .doc = "oustaloup: upper end of the band, below the Nyquist frequency pi * rate"})),
      oustaloup_order_(DeclareInteger(
          "oustaloup_order", {.default_value = FractionalPiLaw::kDefaultOustaloupOrder,
                              .min = 0,
                              .max = 50,
                              .doc = "oustaloup: N, the filter has 2N + 1 first-order sections"})),
      output_min_(DeclareReal("output_min", controller::OutputMin())),
      output_max_(DeclareReal("output_max", controller::OutputMax())),
      anti_windup_(DeclareEnum<PidLaw::AntiWindup>("anti_windup", controller::AntiWindup())),
      back_calculation_gain_(
          DeclareReal("back_calculation_gain", controller::BackCalculationGain())),
      bumpless_start_(DeclareBool(
          "bumpless_start",
          {.default_value = true,
           .doc = "the first command after activation is the feedforward (0 without one), "
                  "not a jump by kp times the error"})),
      reference_(DeclareInput<msg::Scalar>("reference", {.doc = "setpoint r"})),
      measurement_(DeclareInput<msg::Scalar>("measurement", {.doc = "controlled variable y"})),
      feedforward_(DeclareInput<msg::Scalar>(
          "feedforward", {.doc = "added to the command before saturation", .required = false})),
      command_(DeclareOutput<msg::Scalar>(
          "command", {.doc = "actuator command u", .safe_value = msg::Scalar{}})) {
  SetPeriodicTrigger(kDefaultRateHz);
}

Status FractionalPi::ReadOptions(FractionalPiLaw::Options& options) const {
  options = {.kp = kp_,
             .ki = ki_,
             .lambda = lambda_,
             .discretisation = discretisation_,
             .memory = static_cast<std::size_t>(memory_),
             .band = {.low = oustaloup_low_frequency_, .high = oustaloup_high_frequency_},
             .oustaloup_order = static_cast<int>(oustaloup_order_),
             .limits = {.min = output_min_, .max = output_max_},
             .anti_windup = anti_windup_,
             .back_calculation_gain = back_calculation_gain_,
             .bumpless_start = bumpless_start_};
  if (!(lambda_ > 0.0 && lambda_ < 2.0)) {
    return Status::Error("lambda must lie strictly between 0 and 2 (it is " +
                         FormatParameterValue(lambda_) +
                         "): 0 is no integral at all, 2 a double integrator the PI cannot "
                         "stabilise with a positive phase margin");
  }
  if (Status s = controller::CheckSaturation(output_min_, output_max_, anti_windup_,
                                             back_calculation_gain_);
      !s.ok()) {
    return s;
  }
  if (discretisation_ == FractionalPiLaw::Discretisation::kOustaloup) {
    if (!(oustaloup_low_frequency_ > 0.0)) {
      return Status::Error("oustaloup_low_frequency must be greater than 0 (it is " +
                           FormatParameterValue(oustaloup_low_frequency_) + ")");
    }
    if (Status s = RequireLess("oustaloup_low_frequency", oustaloup_low_frequency_,
                               "oustaloup_high_frequency", oustaloup_high_frequency_);
        !s.ok()) {
      return s;
    }
  }
  return Status::Ok();
}

Status FractionalPi::CheckParameters() const {
  FractionalPiLaw::Options options;
  return ReadOptions(options);
}

Status FractionalPi::Configure(const ConfigureContext&) {
  FractionalPiLaw::Options options;
  if (Status s = ReadOptions(options); !s.ok()) return s;
  law_.emplace(options);  // the Grünwald-Letnikov coefficients and buffer, allocated once
  period_ns_ = 0;
  return Status::Ok();
}

Status FractionalPi::Activate() {
  law_->Reset();
  return Status::Ok();
}

StepResult FractionalPi::Step(const StepContext& context) {
  StepResult result;
  const std::optional<controller::LoopInputs> in = controller::ReadLoopInputs(
      log(), context, reference_, measurement_, feedforward_, command_, result);
  if (!in) return result;
  if (period_ns_ != context.period_ns) {
    // The period is the graph's rate, known from the first step on; discretising at it is
    // arithmetic on what Configure allocated.
    const double period = NsToSeconds(context.period_ns);
    if (discretisation_ == FractionalPiLaw::Discretisation::kOustaloup &&
        !(oustaloup_high_frequency_ < std::numbers::pi / period)) {
      log().Error(
          "oustaloup_high_frequency (%g rad/s) must be below the Nyquist frequency pi * rate "
          "(%g rad/s at %g Hz): lower it or raise the rate",
          oustaloup_high_frequency_, std::numbers::pi / period, 1.0 / period);
      return StepResult::kError;
    }
    law_->SetPeriod(period);
    period_ns_ = context.period_ns;
  }
  msg::Scalar command;
  command.value(
      law_->Step(in->reference, in->measurement, NsToSeconds(context.dt_ns), in->feedforward));
  command_.Write(command);
  return StepResult::kOk;
}

}  // namespace plexus::std_blocks
