// File: std/fractional_pi/oustaloup.h
//
// Oustaloup's recursive approximation of s^order over a frequency band [low, high] (rad/s)
// (A. Oustaloup, F. Levron, B. Mathieu, F. M. Nanot, "Frequency-band complex noninteger
// differentiator: characterization and synthesis", IEEE Trans. Circuits Syst. I 47(1), 2000):
//
//   s^order ~ K prod_{k=-N}^{N} (s + z_k) / (s + p_k),   |order| < 1,
//   z_k = low (high/low)^((k + N + (1 - order)/2) / (2N + 1))
//   p_k = low (high/low)^((k + N + (1 + order)/2) / (2N + 1))
//   K   = high^order
//
// 2N + 1 first-order sections whose zeros and poles alternate, spaced evenly on a log scale, so
// the phase ripples around order * 90 deg inside the band. Below `low` the approximation tends
// to the constant low^order, above `high` to high^order. Each section is discretised by Tustin's
// bilinear transform at the sample period and run in transposed direct form II.
// The constructor allocates; SetPeriod() and Step() do not. Not thread-safe.
//
// Example (an approximate half integral over 0.01 .. 100 rad/s, 9 sections, at 100 Hz):
//   plexus::std_blocks::Oustaloup half(-0.5, {.low = 0.01, .high = 100.0}, 4);
//   half.SetPeriod(0.01);
//   double y = half.Step(1.0);
#pragma once

#include <complex>
#include <cstddef>
#include <vector>

namespace plexus::std_blocks {

class Oustaloup {
 public:
  struct Band {
    double low = 0.0;   // rad/s, > 0
    double high = 0.0;  // rad/s, > low
  };

  // Requires |order| < 1, 0 < band.low < band.high, order_n >= 0 (2 order_n + 1 sections).
  Oustaloup(double order, Band band, int order_n);

  // The continuous approximation at complex frequency s (for loop analysis and tests).
  std::complex<double> Response(std::complex<double> s) const;

  // Discretises every section at the sample period (s, > 0): high must lie below the Nyquist
  // frequency pi / period (the caller checks). Resets the state. Allocates nothing.
  void SetPeriod(double period);
  void Reset();
  // Takes x[n], returns the approximation's output y[n].
  double Step(double x);

  std::size_t sections() const { return sections_.size(); }

 private:
  struct Section {
    double zero = 0.0;  // z_k, rad/s
    double pole = 0.0;  // p_k, rad/s
    // y = b0 x + state; state = b1 x - a1 y (transposed direct form II)
    double b0 = 1.0;
    double b1 = 0.0;
    double a1 = 0.0;
    double state = 0.0;
  };
  double gain_;  // K
  std::vector<Section> sections_;
};

}  // namespace plexus::std_blocks
