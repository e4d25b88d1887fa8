#include "std/pid/pid.h"

#include <cmath>
#include <utility>

#include "std/common/checks.h"
#include "std/pid/controller_parameters.h"

namespace plexus::std_blocks {

Pid::Pid()
    : kp_(DeclareReal("kp", {.default_value = 1.0,
                             .min = 0.0,
                             .doc = "proportional gain, command per unit of error"})),
      ki_(DeclareReal("ki", {.default_value = 0.0,
                             .min = 0.0,
                             .unit = "1/s",
                             .doc = "integral gain, command per unit of error and second"})),
      kd_(DeclareReal("kd", {.default_value = 0.0,
                             .min = 0.0,
                             .unit = "s",
                             .doc = "derivative gain, command per unit of error rate"})),
      output_min_(DeclareReal("output_min", controller::OutputMin())),
      output_max_(DeclareReal("output_max", controller::OutputMax())),
      derivative_on_(DeclareEnum<PidLaw::DerivativeOn>(
          "derivative_on", {.choices = {{"error", PidLaw::DerivativeOn::kError},
                                        {"measurement", PidLaw::DerivativeOn::kMeasurement}},
                            .default_value = PidLaw::DerivativeOn::kMeasurement,
                            .doc = "differentiate the error, or the measurement (no "
                                   "derivative kick on reference steps)"})),
      derivative_filter_time_constant_(
          DeclareReal("derivative_filter_time_constant",
                      {.default_value = 0.0,
                       .min = 0.0,
                       .unit = "s",
                       .doc = "time constant of the derivative's low-pass filter; 0: unfiltered"})),
      anti_windup_(DeclareEnum<PidLaw::AntiWindup>("anti_windup", controller::AntiWindup())),
      back_calculation_gain_(
          DeclareReal("back_calculation_gain", controller::BackCalculationGain())),
      schedule_(DeclareEnum<Schedule>(
          "schedule", {.choices = {{"none", Schedule::kNone},
                                   {"piecewise", Schedule::kPiecewise},
                                   {"fuzzy", Schedule::kFuzzy}},
                       .default_value = Schedule::kNone,
                       .doc = "gains scheduled on the reference: none (kp, ki, kd), piecewise "
                              "(constant per subrange) or fuzzy (linear between subranges)"})),
      schedule_bounds_(DeclareRealArray(
          "schedule_bounds", {.default_value = std::vector<double>{},
                              .doc = "increasing reference values b_0 .. b_m that cut the "
                                     "reference range into m subranges, unit of the reference"})),
      kp_schedule_(DeclareRealArray("kp_schedule",
                                    {.default_value = std::vector<double>{},
                                     .min = 0.0,
                                     .doc = "kp of each subrange (at its midpoint for fuzzy)"})),
      ki_schedule_(DeclareRealArray("ki_schedule", {.default_value = std::vector<double>{},
                                                    .min = 0.0,
                                                    .unit = "1/s",
                                                    .doc = "ki of each subrange"})),
      kd_schedule_(DeclareRealArray("kd_schedule",
                                    {.default_value = std::vector<double>{},
                                     .min = 0.0,
                                     .unit = "s",
                                     .doc = "kd of each subrange; empty: 0 in every subrange"})),
      reference_(DeclareInput<msg::Scalar>("reference", {.doc = "setpoint r"})),
      measurement_(DeclareInput<msg::Scalar>("measurement", {.doc = "controlled variable y"})),
      feedforward_(DeclareInput<msg::Scalar>(
          "feedforward", {.doc = "added to the command before saturation", .required = false})),
      gains_input_(DeclareInput<msg::PidGains>(
          "gains", {.doc = "gains that replace kp, ki and kd from their first sample (a tuner's)",
                    .required = false})),
      command_(DeclareOutput<msg::Scalar>(
          "command", {.doc = "actuator command u", .safe_value = msg::Scalar{}})) {
  SetPeriodicTrigger(kDefaultRateHz);
}

Status Pid::ReadSettings(Settings& settings) const {
  settings.options = {.limits = {.min = output_min_, .max = output_max_},
                      .derivative_on = derivative_on_,
                      .derivative_filter_time_constant = derivative_filter_time_constant_,
                      .anti_windup = anti_windup_,
                      .back_calculation_gain = back_calculation_gain_};
  if (Status s = controller::CheckSaturation(output_min_, output_max_, anti_windup_,
                                             back_calculation_gain_);
      !s.ok()) {
    return s;
  }
  return ReadSchedule(settings.schedule);
}

Status Pid::ReadSchedule(std::optional<GainSchedule>& gain_schedule) const {
  gain_schedule.reset();
  if (schedule_ == Schedule::kNone) {
    // Schedule values without a schedule are a half-edited graph, not something to ignore.
    for (const auto& [name, values] :
         {std::pair{"schedule_bounds", &schedule_bounds_}, std::pair{"kp_schedule", &kp_schedule_},
          std::pair{"ki_schedule", &ki_schedule_}, std::pair{"kd_schedule", &kd_schedule_}}) {
      if (!values->empty()) {
        return Status::Error(std::string(name) +
                             " is set but schedule is none (set schedule to piecewise or fuzzy, "
                             "or remove it)");
      }
    }
    return Status::Ok();
  }
  const std::size_t subranges = schedule_bounds_.empty() ? 0 : schedule_bounds_.size() - 1;
  for (const auto& [name, values] :
       {std::pair{"kp_schedule", &kp_schedule_}, std::pair{"ki_schedule", &ki_schedule_},
        std::pair{"kd_schedule", &kd_schedule_}}) {
    const bool optional_and_empty = values == &kd_schedule_ && values->empty();
    if (values->size() != subranges && !optional_and_empty) {
      return Status::Error(std::string(name) + " has " + std::to_string(values->size()) +
                           " values, but schedule_bounds (" +
                           FormatParameterValue(schedule_bounds_) + ") makes " +
                           std::to_string(subranges) + " subranges");
    }
  }
  std::vector<PidLaw::Gains> gains(subranges);
  for (std::size_t j = 0; j < subranges; ++j) {
    gains[j] = {.kp = kp_schedule_[j],
                .ki = ki_schedule_[j],
                .kd = kd_schedule_.empty() ? 0.0 : kd_schedule_[j]};
  }
  Result<GainSchedule> created = GainSchedule::Create(
      schedule_ == Schedule::kPiecewise ? GainSchedule::Interpolation::kPiecewiseConstant
                                        : GainSchedule::Interpolation::kPiecewiseLinear,
      schedule_bounds_, std::move(gains));
  if (!created.ok()) return Status(created.code(), "schedule_bounds: " + created.message());
  gain_schedule = std::move(created).value();
  return Status::Ok();
}

Status Pid::CheckParameters() const {
  Settings settings;
  return ReadSettings(settings);
}

Status Pid::Configure(const ConfigureContext&) {
  Settings settings;
  if (Status s = ReadSettings(settings); !s.ok()) return s;
  law_ = PidLaw(settings.options);
  gain_schedule_ = std::move(settings.schedule);
  return Status::Ok();
}

Status Pid::Activate() {
  gains_ = {.kp = kp_, .ki = ki_, .kd = kd_};  // until the gains input says otherwise
  law_.Reset();
  return Status::Ok();
}

StepResult Pid::Step(const StepContext& context) {
  // Before anything can return: every input is consumed after each step, so a gains sample must
  // be taken in the step that sees it.
  if (gains_input_.HasNew()) {
    if (gain_schedule_) {
      log().Error(
          "a sample on the gains input, but schedule is %s: one of them must set the "
          "gains (unbind gains, or set schedule none)",
          ChoiceName(schedule_).c_str());
      return StepResult::kError;
    }
    const msg::PidGains& given = gains_input_.Latest();
    if (!std::isfinite(given.kp()) || !std::isfinite(given.ki()) || !std::isfinite(given.kd()) ||
        given.kp() < 0 || given.ki() < 0 || given.kd() < 0) {
      // Kept out of the law: a negative or NaN gain would destabilise or poison the loop.
      log().Error("gains input refused: kp %g, ki %g, kd %g (each must be finite and >= 0)",
                  given.kp(), given.ki(), given.kd());
      return StepResult::kError;
    }
    const PidLaw::Gains next{.kp = given.kp(), .ki = given.ki(), .kd = given.kd()};
    if (next.kp != gains_.kp || next.ki != gains_.ki || next.kd != gains_.kd) {
      // New gains on the input start the law afresh: a tuner's experiment must not inherit the
      // integral of the candidate before it (with ki 0 it would stay frozen the whole run).
      law_.Reset();
    }
    gains_ = next;
  }
  StepResult result;
  const std::optional<controller::LoopInputs> in = controller::ReadLoopInputs(
      log(), context, reference_, measurement_, feedforward_, command_, result);
  if (!in) return result;
  msg::Scalar command;
  const PidLaw::Gains gains = gain_schedule_ ? gain_schedule_->At(in->reference) : gains_;
  command.value(law_.Step(in->reference, in->measurement, NsToSeconds(context.dt_ns), gains,
                          in->feedforward));
  command_.Write(command);
  return StepResult::kOk;
}

}  // namespace plexus::std_blocks
