// File: std/fractional_pi/fractional_pi_law.h
//
// The discrete fractional-order PI law of std/FractionalPi, C(s) = kp + ki s^-lambda with
// 0 < lambda < 2, as a plain class (README.md derives each line). The fractional integral is
// split into an integer integral of a fractional derivative of order mu = 1 - lambda,
//
//   ki s^-lambda = (1/s) * ki s^mu,
//
// so that the only state that grows without bound is an ordinary integrator, which keeps its
// integral action whatever the approximation of s^mu, and to which PidLaw's anti-windup applies
// unchanged. Per step n, with the nominal period h and the measured interval dt_n:
//   e_n = r_n - y_n
//   v_n = ki D^mu e_n                    Grünwald-Letnikov over `memory` samples, or Oustaloup
//   I_n = anti-windup(I_{n-1} + v_n dt_n)                          PidLaw::LimitedIntegral
//   u_n = clamp(kp e_n + I_n + ff_n, min, max)
// With dt_n = h and the Grünwald-Letnikov memory not yet full, I_n is exactly the
// Grünwald-Letnikov sum of s^-lambda, ki h^lambda sum_j w_j(-lambda) e_{n-j}.
//
// Example:
//   plexus::std_blocks::FractionalPiLaw fopi({.kp = 0.27, .ki = 1.49, .lambda = 0.9});
//   fopi.SetPeriod(0.025);
//   double command = fopi.Step(reference, measurement, 0.025);
//
// Not thread-safe. The constructor allocates; SetPeriod(), Reset() and Step() do not.
#pragma once

#include <cstddef>
#include <variant>

#include "std/fractional_pi/grunwald_letnikov.h"
#include "std/fractional_pi/oustaloup.h"
#include "std/pid/pid_law.h"

namespace plexus::std_blocks {

class FractionalPiLaw {
 public:
  enum class Discretisation { kGrunwaldLetnikov, kOustaloup };

  // The defaults std/FractionalPi declares, chosen by measurement (README.md, "Choosing the
  // defaults"): a memory that reaches the sampling floor of both of the soft neck's loops, and
  // a band and order whose loop error matches it.
  static constexpr std::size_t kDefaultMemory = 400;
  static constexpr Oustaloup::Band kDefaultBand = {.low = 0.01, .high = 100.0};
  static constexpr int kDefaultOustaloupOrder = 3;

  struct Options {
    double kp = 1.0;      // command per unit of error
    double ki = 0.0;      // command per unit of error and second^lambda
    double lambda = 1.0;  // order of the integral, 0 < lambda < 2
    Discretisation discretisation = Discretisation::kGrunwaldLetnikov;
    std::size_t memory = kDefaultMemory;           // Grünwald-Letnikov samples, >= 1
    Oustaloup::Band band = kDefaultBand;           // Oustaloup's band, rad/s
    int oustaloup_order = kDefaultOustaloupOrder;  // N: 2N + 1 sections
    PidLaw::Limits limits;
    PidLaw::AntiWindup anti_windup = PidLaw::AntiWindup::kClamping;
    double back_calculation_gain = 1.0;  // 1/s, > 0 with kBackCalculation
    // The first step's command is the feedforward: the integral starts at -kp e_0.
    bool bumpless_start = true;
  };

  // The parts of the latest command, for logging and tests.
  struct Terms {
    double proportional = 0.0;
    double integral = 0.0;  // I_n
    double feedforward = 0.0;
    double unsaturated = 0.0;
    double command = 0.0;
  };

  explicit FractionalPiLaw(const Options& options);

  // The nominal sample period h (s, > 0) the fractional operator is discretised at; forgets
  // the history, as Reset().
  void SetPeriod(double period);
  // Forgets the integral and the fractional operator's history, as at the start of a run.
  void Reset();
  // One control step, `dt` seconds (> 0, measured) after the previous one.
  double Step(double reference, double measurement, double dt, double feedforward = 0.0);

  const Options& options() const { return options_; }
  const Terms& terms() const { return terms_; }

 private:
  Options options_;
  // Only limits, anti_windup and back_calculation_gain are set: PidLaw::LimitedIntegral's view.
  PidLaw::Options saturation_;
  std::variant<GrunwaldLetnikov, Oustaloup> derivative_;  // D^mu, mu = 1 - lambda
  double integral_ = 0.0;
  bool started_ = false;
  Terms terms_;
};

}  // namespace plexus::std_blocks
