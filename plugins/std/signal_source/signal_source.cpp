#include "std/signal_source/signal_source.h"

#include <cmath>
#include <numbers>

namespace plexus::std_blocks {

SignalSource::SignalSource()
    : waveform_(DeclareEnum<Waveform>("waveform", {.choices = {{"step", Waveform::kStep},
                                                               {"ramp", Waveform::kRamp},
                                                               {"sine", Waveform::kSine},
                                                               {"square", Waveform::kSquare},
                                                               {"chirp", Waveform::kChirp}},
                                                   .default_value = Waveform::kStep,
                                                   .doc = "shape of the signal"})),
      amplitude_(DeclareReal("amplitude", {.default_value = 1.0,
                                           .runtime_changeable = true,
                                           .doc = "height of the step and the ramp; peak "
                                                  "deviation from offset of sine, square and "
                                                  "chirp"})),
      offset_(DeclareReal("offset", {.default_value = 0.0,
                                     .runtime_changeable = true,
                                     .doc = "value before the step and the ramp; centre of "
                                            "sine, square and chirp"})),
      frequency_(DeclareReal("frequency", {.default_value = 1.0,
                                           .min = 0.0,
                                           .unit = "Hz",
                                           .doc = "frequency of sine and square; start frequency "
                                                  "of chirp"})),
      phase_(DeclareReal("phase", {.default_value = 0.0,
                                   .unit = "rad",
                                   .doc = "phase at t = 0 of sine, square and chirp"})),
      start_time_(DeclareReal("start_time", {.default_value = 0.0,
                                             .min = 0.0,
                                             .unit = "s",
                                             .doc = "time of the step, start of the ramp, after "
                                                    "the first step"})),
      chirp_end_frequency_(
          DeclareReal("chirp_end_frequency", {.default_value = 10.0,
                                              .min = 0.0,
                                              .unit = "Hz",
                                              .doc = "frequency of chirp at t = chirp_duration and "
                                                     "after"})),
      chirp_duration_(
          DeclareReal("chirp_duration", {.default_value = 10.0,
                                         .min = 1e-9,
                                         .unit = "s",
                                         .doc = "time the chirp takes to sweep from frequency to "
                                                "chirp_end_frequency"})),
      ramp_duration_(
          DeclareReal("ramp_duration", {.default_value = 1.0,
                                        .min = 1e-9,
                                        .unit = "s",
                                        .doc = "time the ramp takes to rise from offset to offset "
                                               "+ amplitude"})),
      y_(DeclareOutput<msg::Scalar>("y", {.doc = "the signal"})) {
  SetPeriodicTrigger(kDefaultRateHz);
}

Status SignalSource::Configure(const ConfigureContext&) {
  step_time_ns_ = SecondsToNs(start_time_);
  ramp_end_ns_ = SecondsToNs(start_time_ + ramp_duration_);
  return Status::Ok();
}

Status SignalSource::Activate() {
  start_ns_.reset();
  return Status::Ok();
}

StepResult SignalSource::Step(const StepContext& context) {
  if (!start_ns_) start_ns_ = context.now_ns;
  msg::Scalar y;
  y.value(ValueAt(context.now_ns - *start_ns_));
  y_.Write(y);
  return StepResult::kOk;
}

double SignalSource::CyclesAt(double t) const {
  if (waveform_ != Waveform::kChirp) return frequency_ * t;
  // f(t) = f0 + (f1 - f0) t / T rises linearly to f1 at T and stays there; the phase is its
  // integral, so the signal stays continuous at T.
  const double f0 = frequency_;
  const double f1 = chirp_end_frequency_;
  const double duration = chirp_duration_;
  if (t <= duration) return f0 * t + (f1 - f0) * t * t / (2.0 * duration);
  return (f0 + f1) * duration / 2.0 + f1 * (t - duration);
}

double SignalSource::ValueAt(TimeNs elapsed_ns) const {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  const double t = NsToSeconds(elapsed_ns);
  switch (waveform_) {
    case Waveform::kStep:
      return elapsed_ns < step_time_ns_ ? offset_ : offset_ + amplitude_;
    case Waveform::kRamp:
      if (elapsed_ns <= step_time_ns_) return offset_;
      if (elapsed_ns >= ramp_end_ns_) return offset_ + amplitude_;
      return offset_ + amplitude_ * NsToSeconds(elapsed_ns - step_time_ns_) / ramp_duration_;
    case Waveform::kSine:
    case Waveform::kChirp:
      return offset_ + amplitude_ * std::sin(kTwoPi * CyclesAt(t) + phase_);
    case Waveform::kSquare: {
      // High for the first half of each cycle, where the sine of the same phase is positive.
      const double cycles = CyclesAt(t) + phase_ / kTwoPi;
      const bool first_half = cycles - std::floor(cycles) < 0.5;
      return offset_ + (first_half ? amplitude_ : -amplitude_);
    }
  }
  return offset_;
}

}  // namespace plexus::std_blocks
