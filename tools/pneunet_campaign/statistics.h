// The statistics of Table III: median and quartiles of a trial set.
#pragma once

#include <vector>

namespace plexus::pneunet_campaign {

// The p-quantile (0 <= p <= 1) of `values` by linear interpolation between order statistics: with
// the values sorted as x_0 <= ... <= x_{n-1} and h = (n - 1) p, Q(p) = x_floor(h) + (h - floor(h))
// (x_floor(h)+1 - x_floor(h)). This is definition 7 of Hyndman and Fan (1996), the default of
// numpy.percentile and so of matplotlib's box plots, so the table and Fig. 10's boxes agree.
// Q(0.5) is the usual median. Requires a non-empty `values`.
double Quantile(std::vector<double> values, double p);

struct Summary {
  double median = 0.0;
  double p25 = 0.0;
  double p75 = 0.0;
};
Summary Summarize(const std::vector<double>& values);

}  // namespace plexus::pneunet_campaign
