// File: std/fractional_pi/grunwald_letnikov.h
//
// The Grünwald-Letnikov approximation of the fractional operator s^order (a derivative for
// order > 0, an integral for order < 0) at a fixed sample period h, over a memory of the last
// `memory` samples (Podlubny, "Fractional Differential Equations", 1999, sec. 2.2 and 7.3):
//
//   D^order x[n] = h^-order * sum_{j=0}^{memory-1} w_j x[n-j],
//   w_0 = 1,  w_j = w_{j-1} (1 - (1 + order) / j)     (the binomial coefficients of (1 -
//   z^-1)^order)
//
// with x = 0 before the first sample. The coefficients and the ring buffer of past samples are
// allocated by the constructor; Step() allocates nothing. Not thread-safe.
//
// Example (the half derivative of a unit step at 100 Hz):
//   plexus::std_blocks::GrunwaldLetnikov half(0.5, 1000);
//   half.SetPeriod(0.01);
//   double y = half.Step(1.0);
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace plexus::std_blocks {

class GrunwaldLetnikov {
 public:
  // Requires memory >= 1; any real order.
  GrunwaldLetnikov(double order, std::size_t memory);

  // The sample period h (s, > 0); the output scales by h^-order. Allocates nothing.
  void SetPeriod(double period);
  // Forgets every past sample (x = 0 before the next one).
  void Reset();
  // Takes x[n], returns D^order x[n].
  double Step(double x);

  double order() const { return order_; }
  std::span<const double> coefficients() const { return coefficients_; }

 private:
  double order_;
  std::vector<double> coefficients_;  // w_0 .. w_{memory-1}
  std::vector<double> history_;       // ring buffer; history_[newest_] is x[n]
  std::size_t newest_ = 0;
  double scale_ = 1.0;  // h^-order
};

}  // namespace plexus::std_blocks
