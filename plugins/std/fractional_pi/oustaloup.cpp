#include "std/fractional_pi/oustaloup.h"

#include <cmath>

namespace plexus::std_blocks {

Oustaloup::Oustaloup(double order, Band band, int order_n)
    : gain_(std::pow(band.high, order)), sections_(static_cast<std::size_t>(2 * order_n + 1)) {
  const double ratio = band.high / band.low;
  const double count = 2.0 * order_n + 1.0;
  for (int k = -order_n; k <= order_n; ++k) {
    Section& section = sections_[static_cast<std::size_t>(k + order_n)];
    section.zero = band.low * std::pow(ratio, (k + order_n + (1.0 - order) / 2.0) / count);
    section.pole = band.low * std::pow(ratio, (k + order_n + (1.0 + order) / 2.0) / count);
  }
}

std::complex<double> Oustaloup::Response(std::complex<double> s) const {
  std::complex<double> response = gain_;
  for (const Section& section : sections_) response *= (s + section.zero) / (s + section.pole);
  return response;
}

void Oustaloup::SetPeriod(double period) {
  // s = c (1 - z^-1) / (1 + z^-1), c = 2 / h: (s + z) / (s + p) becomes
  // ((c + z) + (z - c) z^-1) / ((c + p) + (p - c) z^-1).
  const double c = 2.0 / period;
  for (Section& section : sections_) {
    const double denominator = c + section.pole;
    section.b0 = (c + section.zero) / denominator;
    section.b1 = (section.zero - c) / denominator;
    section.a1 = (section.pole - c) / denominator;
  }
  Reset();
}

void Oustaloup::Reset() {
  for (Section& section : sections_) section.state = 0.0;
}

double Oustaloup::Step(double x) {
  double signal = gain_ * x;
  for (Section& section : sections_) {
    const double y = section.b0 * signal + section.state;
    section.state = section.b1 * signal - section.a1 * y;
    signal = y;
  }
  return signal;
}

}  // namespace plexus::std_blocks
