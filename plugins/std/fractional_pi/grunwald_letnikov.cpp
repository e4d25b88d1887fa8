#include "std/fractional_pi/grunwald_letnikov.h"

#include <algorithm>
#include <cmath>

namespace plexus::std_blocks {
namespace {

// sum a[j] b[j] over j < n in four interleaved partial sums, which the compiler keeps in vector
// registers (one running sum is a chain of dependent additions it may not reorder): about a
// quarter of the cycles at the default 400 samples.
double Dot(const double* a, const double* b, std::size_t n) {
  double partial[4] = {0.0, 0.0, 0.0, 0.0};
  std::size_t j = 0;
  for (; j + 4 <= n; j += 4) {
    for (std::size_t k = 0; k < 4; ++k) partial[k] += a[j + k] * b[j + k];
  }
  for (; j < n; ++j) partial[0] += a[j] * b[j];
  return (partial[0] + partial[1]) + (partial[2] + partial[3]);
}

}  // namespace

GrunwaldLetnikov::GrunwaldLetnikov(double order, std::size_t memory)
    : order_(order), coefficients_(memory), history_(memory, 0.0) {
  // The recursion is the ratio of consecutive binomial coefficients: no factorials, no Gamma
  // function, and no loss of precision for long memories.
  coefficients_[0] = 1.0;
  for (std::size_t j = 1; j < memory; ++j) {
    coefficients_[j] = coefficients_[j - 1] * (1.0 - (1.0 + order) / static_cast<double>(j));
  }
}

void GrunwaldLetnikov::SetPeriod(double period) { scale_ = std::pow(period, -order_); }

void GrunwaldLetnikov::Reset() {
  std::fill(history_.begin(), history_.end(), 0.0);
  newest_ = 0;
}

double GrunwaldLetnikov::Step(double x) {
  const std::size_t memory = history_.size();
  newest_ = newest_ == 0 ? memory - 1 : newest_ - 1;
  history_[newest_] = x;
  // Newest first from newest_ to the end of the buffer, then the older part from its start:
  // two straight loops instead of a modulo per sample.
  const std::size_t first_part = memory - newest_;
  return scale_ * (Dot(coefficients_.data(), history_.data() + newest_, first_part) +
                   Dot(coefficients_.data() + first_part, history_.data(), memory - first_part));
}

}  // namespace plexus::std_blocks
