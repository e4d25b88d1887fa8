#include "std/fractional_pi/grunwald_letnikov.h"

#include <algorithm>
#include <cmath>

namespace plexus::std_blocks {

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
  double sum = 0.0;
  for (std::size_t j = 0; j < first_part; ++j) sum += coefficients_[j] * history_[newest_ + j];
  for (std::size_t j = first_part; j < memory; ++j) {
    sum += coefficients_[j] * history_[j - first_part];
  }
  return scale_ * sum;
}

}  // namespace plexus::std_blocks
