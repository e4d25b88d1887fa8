// File: std/fractional_pi/loop_analysis.h
//
// Frequency- and time-domain analysis of a fractional-order PI, C(s) = kp + ki s^-lambda, on a
// first-order plant k / (tau s + 1) or on a motor a / (s + a) * k_enc / s (position from a
// velocity command through an encoder gain): the open loop L(jw) = C(jw) G(jw), its gain
// crossover frequency, phase margin and phase slope there (a flat phase keeps the phase margin
// when the plant's gain changes: Monje et al., "Tuning and auto-tuning of fractional order
// controllers for industry applications", Control Eng. Pract. 16, 2008), and the exact
// continuous-time closed-loop step response by numerical inverse Laplace transform (the fixed
// Talbot contour: Abate and Valkó, "Multi-precision Laplace transform inversion", Int. J. Numer.
// Meth. Eng. 60, 2004). README.md ("Loop analysis") says how each number is computed.
//
// Example (the IMU loop of the soft neck, eqs. 17 and 18):
//   using namespace plexus::std_blocks;
//   const LoopMargins m = AnalyseLoop({.kp = 0.2702503, .ki = 1.4920678, .lambda = 0.9},
//                                     Plant::FirstOrder(0.65, 0.156));
//   // m.crossover ~ 1 rad/s, m.phase_margin_deg ~ 100
#pragma once

#include <complex>
#include <functional>
#include <optional>

namespace plexus::std_blocks {

struct FractionalPiGains {
  double kp = 0.0;
  double ki = 0.0;
  double lambda = 1.0;  // C(s) = kp + ki s^-lambda, 0 < lambda < 2
};

// kp + ki s^-lambda on the principal branch (cut along the negative real axis).
std::complex<double> FractionalPiResponse(const FractionalPiGains& gains, std::complex<double> s);

class Plant {
 public:
  // k / (tau s + 1); tau > 0.
  static Plant FirstOrder(double gain, double time_constant);
  // pole / (s + pole) * encoder_gain / s; pole > 0 (eq. 4 of the soft-neck paper: 54.89, 6).
  static Plant Motor(double pole, double encoder_gain);

  std::complex<double> Response(std::complex<double> s) const;
  // arg G(jw) in radians, continuous in w (the integrator's -pi/2 included): not wrapped into
  // (-pi, pi] as the argument of the product would be.
  double Phase(double w) const;

 private:
  Plant(double gain, double pole, bool integrator)
      : gain_(gain), pole_(pole), integrator_(integrator) {}
  double gain_;  // DC gain of the lag (k), or the encoder gain
  double pole_;  // rad/s
  bool integrator_;
};

struct LoopMargins {
  double crossover = 0.0;                   // w_c, rad/s: |L(j w_c)| = 1
  double phase_margin_deg = 0.0;            // 180 + arg L(j w_c), deg
  double phase_slope_deg_per_decade = 0.0;  // d arg L / d log10 w at w_c
  double phase_slope_per_rad_s = 0.0;       // d arg L / d w at w_c, deg per rad/s (Monje's)
};

// The margins of C G; nullopt when |L(jw)| does not cross 1 between 1e-6 and 1e6 rad/s.
std::optional<LoopMargins> AnalyseLoop(const FractionalPiGains& gains, const Plant& plant);

// arg L(jw), deg, continuous in w.
double OpenLoopPhaseDeg(const FractionalPiGains& gains, const Plant& plant, double w);

// The unit step response of the closed loop C G / (1 + C G) at time t > 0, by the fixed Talbot
// inversion with `terms` terms (about 0.6 terms significant digits until double rounding
// limits it; 32 gives ~1e-9 on the tests' transforms).
double ClosedLoopStepResponse(const FractionalPiGains& gains, const Plant& plant, double t,
                              int terms = 32);

// f(t) from its Laplace transform F by the fixed Talbot contour; F must be analytic to the
// right of the contour (every singularity on the negative real axis or in the left half plane
// close enough to it: README.md).
double InverseLaplace(const std::function<std::complex<double>(std::complex<double>)>& transform,
                      double t, int terms = 32);

}  // namespace plexus::std_blocks
