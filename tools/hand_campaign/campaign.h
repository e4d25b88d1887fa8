// The hand campaign: the hand paper's experiments (Tables 1-2, Figs. 3-6) in simulation, each a
// lockstep run of a configs/hand graph through the test runner (core/src/testrun/runner.h) with
// --set overrides, measured by the runner's assertions and recorded for the figures. README.md
// says what is chosen and why.
#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "hand/layout/hand_layout.h"
#include "runs.h"
#include "runtime/plugin_loader.h"

namespace plexus::hand_campaign {

// The estimators of campaign_estimation.xml, in the order of Estimation's arrays: the MEKF with
// every plausibility check (criterion (1) passing: README.md, "Criterion (1)"), with none, with
// criterion (1) at its default, with each of criteria (2)-(5) off alone, the chip's fusion.
inline constexpr std::array<const char*, 8> kEstimators = {
    "ring_mekf",     "ring_mekf_unchecked", "ring_mekf_calib2", "ring_mekf_no2",
    "ring_mekf_no3", "ring_mekf_no4",       "ring_mekf_no5",    "bno"};
// Those of them whose lower ring joint angle (r_1 relative to the palm, the paper's measure) is
// measured too, against the truth's.
inline constexpr std::array<const char*, 3> kJointEstimators = {"ring_mekf", "ring_mekf_unchecked",
                                                                "bno"};
inline constexpr std::array<const char*, 3> kPlacements = {"palm_down", "upright", "on_edge"};
// The tracking cases: configs/hand/tracking_<case>.test.xml.
inline constexpr std::array<const char*, 4> kTrackingCases = {"small_steps", "step", "sine",
                                                              "blocked"};

struct CampaignOptions {
  std::string config_directory;  // configs/hand
  std::string output_directory;
  std::vector<std::string> placements = {kPlacements.begin(), kPlacements.end()};
  int repetitions = 5;  // seeds 1 ... repetitions
  double short_s = 70;  // Tables 1 and 2's runs: the MAE over the first short_s of each run
  double long_s = 500;  // Fig. 3(b) and experiment 2.5: the whole run
  double from_s = 1.5;  // the MAE's start: the chips start at 1 s (simulated_sensors.xml)
  // East, on the lower ring phalanx's field from 20 s for 10 s (campaign_estimation.xml); 0: none.
  double disturbance_ut = 30;
  bool tracking = true;  // the tracking cases (r_1, then every DOF), with and without anti-windup
  int jobs = 2;
};

inline constexpr double kNotMeasured = std::numeric_limits<double>::quiet_NaN();

// One estimation run (one placement, one seed): each estimator's MAE of the lower ring phalanx
// against its truth, deg, over [from_s, short_s] and [from_s, long_s].
struct Estimation {
  std::string placement;
  int seed = 0;
  std::string recording;  // relative to the output directory; empty: not recorded
  std::array<double, kEstimators.size()> mae_short_deg{};
  std::array<double, kEstimators.size()> mae_long_deg{};
  // The lower ring joint angle's MAE, deg, per kJointEstimators.
  std::array<double, kJointEstimators.size()> joint_mae_short_deg{};
  std::array<double, kJointEstimators.size()> joint_mae_long_deg{};
};

// One tracking run: the lower ring phalanx against its reference, deg.
struct Tracking {
  std::string name;  // "small_steps"
  bool anti_windup = true;
  // On campaign_closed_loop.xml, the estimate in the loop (false: campaign_tracking.xml, the
  // true angle as the estimate); the error is the true angle's either way.
  bool closed_loop = false;
  double duration_s = 0;
  std::string recording;
  double mean_abs_error_deg = kNotMeasured;   // over [1 s, end]
  double final_max_error_deg = kNotMeasured;  // over the last 1 s
  double settling_s = kNotMeasured;  // the case file's expect_settles, if any; NaN: not settled
};

// The cases every DOF runs at once (campaign_tracking_all.xml).
inline constexpr std::array<const char*, 2> kAllDofCases = {"step", "sine"};

// One run of every DOF at once: each DOF's angle against its reference, deg.
struct AllDofTracking {
  std::string name;  // "step", "sine"
  bool anti_windup = true;
  double duration_s = 0;
  std::string recording;
  std::array<double, hand::kDofCount> mean_abs_error_deg{};   // over [1 s, end]
  std::array<double, hand::kDofCount> final_max_error_deg{};  // over the last 1 s
};

struct CampaignResult {
  std::vector<Estimation> estimations;
  std::vector<Tracking> tracking;
  std::vector<AllDofTracking> all_dofs;
  double simulated_s = 0;
  double wall_s = 0;
};

// Runs every experiment on options.jobs threads, the recordings under runs/. Throws
// std::invalid_argument for bad options, std::runtime_error naming the run that failed.
CampaignResult RunCampaign(const internal::PluginCatalog& plugins, const CampaignOptions& options,
                           const campaign::Progress& progress);

// The mean over the runs of `placement` of an estimator's MAE (long: over the whole run).
double MeanMae(const CampaignResult& result, const std::string& placement, std::size_t estimator,
               bool long_window);

// The tables in markdown beside the paper's numbers.
std::string FormatTable(const CampaignResult& result, const CampaignOptions& options);
// Writes results.csv and table.md into the output directory.
void WriteOutputs(const CampaignResult& result, const CampaignOptions& options);

}  // namespace plexus::hand_campaign
