// What plexus_hand_fit does (README.md): per DOF, the angles of a quasi-static pressure sweep up
// and down, from lockstep runs of the simulated hand or from a recorded CSV of a real one; the
// fitted feedforward tables (hand/tracking_control/feedforward_curve.h); and the graph include
// file that holds hand/TrackingControl with them.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "hand/layout/hand_layout.h"
#include "hand/tracking_control/feedforward_curve.h"
#include "runtime/plugin_loader.h"

namespace plexus::hand_fit {

struct SweepSettings {
  std::string graph;     // configs/hand/sweep.xml
  double step_pa = 5e3;  // between pressure levels
  double max_pa = 2e5;   // the highest level
  double hold_s = 0.5;   // at each level, the angle sampled at its end
  int jobs = 2;
};

// One DOF's sweep: the levels, and the angle at the end of each hold going up and coming down.
struct Sweep {
  std::vector<double> pressures_pa;
  std::vector<double> up_rad;
  std::vector<double> down_rad;
};

using Sweeps = std::array<Sweep, hand::kDofCount>;

// Every DOF swept alone (the others at 0 Pa: the paper's decoupled DOF), one lockstep run each;
// throws std::runtime_error naming the run that failed.
Sweeps RunSweeps(const internal::PluginCatalog& plugins, const SweepSettings& settings);

// A recorded sweep: CSV with the header `dof,pressure_pa,up_rad,down_rad` and one row per DOF
// and level, levels increasing; throws std::runtime_error naming the file and line.
Sweeps ReadSweeps(const std::string& csv_file);

// The fitted table of every DOF; throws std::runtime_error naming the DOF.
std::array<hand::FeedforwardTable, hand::kDofCount> Fit(const Sweeps& sweeps, double min_rise_rad);

// The graph include file: hand/TrackingControl named `controller` with the tables, its ports on
// the topics of configs/hand/README.md; `origin` says where the sweep came from.
std::string ControllerInclude(const std::array<hand::FeedforwardTable, hand::kDofCount>& tables,
                              const std::string& origin);

}  // namespace plexus::hand_fit
