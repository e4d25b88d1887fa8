#include "statistics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace plexus::pneunet_campaign {

double Quantile(std::vector<double> values, double p) {
  if (values.empty()) throw std::invalid_argument("Quantile of no values");
  if (!(p >= 0.0 && p <= 1.0)) throw std::invalid_argument("Quantile: p must be in [0, 1]");
  std::sort(values.begin(), values.end());
  const double position = static_cast<double>(values.size() - 1) * p;
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (position - static_cast<double>(below)) * (values[above] - values[below]);
}

Summary Summarize(const std::vector<double>& values) {
  return {.median = Quantile(values, 0.5),
          .p25 = Quantile(values, 0.25),
          .p75 = Quantile(values, 0.75)};
}

}  // namespace plexus::pneunet_campaign
