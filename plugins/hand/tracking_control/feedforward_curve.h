// File: hand/tracking_control/feedforward_curve.h
//
// The feedforward of hand/TrackingControl: per DOF, the pressure that holds a joint angle on a
// quasi-static sweep, p_ff(th), as a monotone piecewise-linear table (std/common's
// PiecewiseLinear, held at its end values beyond the table). FitFeedforward makes the table from a
// sweep: the chamber held at increasing pressures p_0 < ... < p_n on the way up and again on the
// way down; the bellows' hysteresis makes the two angles at one pressure differ, and the table
// takes their mean (README.md, "Feedforward"). The angle-pressure curve th(p) is then inverted by
// swapping the columns, which needs th strictly increasing: a point whose mean angle does not rise
// by at least min_rise_rad above the last one kept (a flexion stop, noise on a flat stretch) is
// left out.
//
// Example:
//   Result<FeedforwardTable> table = FitFeedforward({0, 5e4, 1e5}, {0.10, 0.9, 1.5},
//                                                   {0.14, 0.95, 1.5}, 1e-3);
//   Result<std_blocks::PiecewiseLinear> ff = MakeFeedforward("index_upper",
//       table->angles_rad, table->pressures_pa);
//   (*ff)(0.925);  // 5e4 Pa
#pragma once

#include <string_view>
#include <vector>

#include "plexus/result.h"
#include "std/common/piecewise_linear.h"

namespace plexus::hand {

struct FeedforwardTable {
  std::vector<double> angles_rad;    // strictly increasing
  std::vector<double> pressures_pa;  // increasing with them
};

// kInvalidArgument unless the three lists have one value per pressure, at least two, all finite,
// the pressures strictly increasing and min_rise_rad >= 0; also when fewer than two points rise.
Result<FeedforwardTable> FitFeedforward(const std::vector<double>& pressures_pa,
                                        const std::vector<double>& up_rad,
                                        const std::vector<double>& down_rad, double min_rise_rad);

// p_ff(th) of DOF `dof` from its table; kInvalidArgument, naming the DOF and the point, unless
// PiecewiseLinear takes the table and the pressures do not decrease (a monotone curve).
Result<std_blocks::PiecewiseLinear> MakeFeedforward(std::string_view dof,
                                                    std::vector<double> angles_rad,
                                                    std::vector<double> pressures_pa);

}  // namespace plexus::hand
