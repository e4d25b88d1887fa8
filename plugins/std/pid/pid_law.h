// File: std/pid/pid_law.h
//
// The discrete PID control law of the std/Pid component, as a plain class that other controllers
// reuse: gain-scheduled PIDs (piecewise or fuzzy K(reference), eq. (4) of the PneuNet study) pass
// the gains of the moment to every Step(), and 2-DOF controllers pass their feedforward, so there
// is one copy of the integrator, derivative filter, saturation and anti-windup.
//
// Per step n, with the measured sample interval dt_n (README.md derives each line):
//   e_n = r_n - y_n
//   P_n = kp e_n
//   I_n = I_{n-1} + ki e_n dt_n                       backward Euler, plus anti-windup below
//   d_n = (Tf d_{n-1} + x_n - x_{n-1}) / (Tf + dt_n)  filtered backward difference, x = e or -y
//   D_n = kd d_n
//   u_n = clamp(P_n + I_n + D_n + ff_n, min, max)
// With constant gains, Tf = 0 and no saturation this is eq. (2) of the PneuNet study exactly.
//
// Example:
//   plexus::std_blocks::PidLaw pid({.limits = {.min = 0.0, .max = 1.0}});
//   const plexus::std_blocks::PidLaw::Gains gains{.kp = 2.0, .ki = 0.5};
//   double duty = pid.Step(reference, measurement, dt, gains);
//
// Not thread-safe; Step() never allocates, locks or blocks.
#pragma once

#include <limits>

namespace plexus::std_blocks {

class PidLaw {
 public:
  struct Gains {
    double kp = 0.0;  // output units per error unit
    double ki = 0.0;  // per second
    double kd = 0.0;  // seconds
  };

  // Output saturation; requires min < max.
  struct Limits {
    double min = -std::numeric_limits<double>::infinity();
    double max = std::numeric_limits<double>::infinity();
  };

  // Differentiating the measurement instead of the error keeps reference steps from kicking the
  // output; both give the same response to disturbances.
  enum class DerivativeOn { kError, kMeasurement };

  enum class AntiWindup {
    kNone,
    // Conditional integration: skip the integral update of a step whose output saturates and
    // whose error would drive the output further into the limit.
    kClamping,
    // The integrator is pulled back by back_calculation_gain * (u - v), v the unsaturated output.
    kBackCalculation,
  };

  struct Options {
    Limits limits;
    DerivativeOn derivative_on = DerivativeOn::kMeasurement;
    // Time constant Tf of the derivative's first-order low-pass filter, s, >= 0; 0: unfiltered.
    double derivative_filter_time_constant = 0.0;
    AntiWindup anti_windup = AntiWindup::kClamping;
    // Tracking gain of kBackCalculation, 1/s, > 0.
    double back_calculation_gain = 1.0;
  };

  // Everything the law remembers between steps.
  struct State {
    // The integral term itself (ki already applied), so that a change of ki between steps leaves
    // the output continuous instead of rescaling everything integrated so far.
    double integral = 0.0;
    // Filtered derivative d_n of the differentiated signal, before kd.
    double derivative = 0.0;
    // The differentiated signal x at the previous step (error or minus the measurement).
    double previous_signal = 0.0;
    // False until the first step: there is nothing to differentiate against yet.
    bool has_previous = false;
  };

  // The parts of the latest command, for logging and tuning.
  struct Terms {
    double proportional = 0.0;
    double integral = 0.0;
    double derivative = 0.0;
    double feedforward = 0.0;
    double unsaturated = 0.0;  // P + I + D + feedforward
    double command = 0.0;      // unsaturated, clamped to the limits
  };

  // Default options: unlimited output, unfiltered derivative on the measurement.
  PidLaw();
  explicit PidLaw(const Options& options);

  // Forgets integral and derivative history, as at the start of a run.
  void Reset();

  // One control step: returns the command for `reference` and `measurement`, `dt` seconds (> 0,
  // the measured interval since the previous step) after it, with `gains` (which may differ from
  // step to step) and `feedforward` added before saturation.
  double Step(double reference, double measurement, double dt, const Gains& gains,
              double feedforward = 0.0);

  const Options& options() const { return options_; }
  const State& state() const { return state_; }
  const Terms& terms() const { return terms_; }

  // The anti-windup of options.anti_windup, for any law with an integral term (std/FractionalPi
  // too): the integral term after a step, from `previous` (the term before it), `candidate` (the
  // term after it without anti-windup) and `rest_of_output` (the unsaturated output without the
  // integral term). Uses options.limits, anti_windup and back_calculation_gain only.
  static double LimitedIntegral(const Options& options, double previous, double candidate,
                                double rest_of_output, double dt);

 private:
  double FilteredDerivative(double signal, double dt);

  Options options_;
  State state_;
  Terms terms_;
};

}  // namespace plexus::std_blocks
