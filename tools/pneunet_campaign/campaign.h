// The PneuNet campaign: Table III of the PneuNet study (sec. IV-B) in simulation. The study's
// six controllers, {ordinary, piecewise, fuzzy} PID x {manual gains of Table II, gains from the
// coordinate-descent tuner}, each tracking a sinusoid at every frequency, trial after trial, each
// trial a lockstep run of configs/pneunet/<variant>.xml through the test runner
// (core/src/testrun/runner.h), which measures metric (7). README.md says what is chosen and why.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "runs.h"
#include "runtime/plugin_loader.h"

namespace plexus::pneunet_campaign {

enum class Variant { kOrdinary, kPiecewise, kFuzzy };
inline constexpr Variant kVariants[] = {Variant::kOrdinary, Variant::kPiecewise, Variant::kFuzzy};
const char* VariantName(Variant variant);   // "ordinary", as in results.csv
const char* VariantTitle(Variant variant);  // "Ordinary PID", as in Table III
const char* GraphFileOf(Variant variant);   // "pid.xml", in the config directory

enum class Tuning { kManual, kAutomatic };
inline constexpr Tuning kTunings[] = {Tuning::kManual, Tuning::kAutomatic};
const char* TuningName(Tuning tuning);  // "manual"

// A controller's gains: one value each for the ordinary PID, one per subrange (in the order of
// schedule_bounds) for the piecewise and fuzzy PIDs.
struct Gains {
  std::vector<double> kp;
  std::vector<double> ki;
  std::vector<double> kd;
};

struct CampaignOptions {
  std::string config_directory;  // holds pid.xml, piecewise_pid.xml, fuzzy_pid.xml, tuning.xml
  std::string output_directory;
  int trials = 25;
  std::uint64_t first_seed = 1;  // trial k (from 1) runs with seed first_seed + k - 1
  std::vector<double> frequencies_hz = {0.05, 0.1, 0.2, 0.5, 1, 2, 5};
  // The reference 45 + 30 sin(2 pi f t) deg of the graphs (configs/pneunet/README.md).
  double offset_deg = 45.0;
  double amplitude_deg = 30.0;
  // Each trial: a lead-in excluded from the metric, then a window of whole periods lasting at
  // least `min_periods` periods and `min_window_s` seconds.
  double lead_in_s = 5.0;
  int min_periods = 3;
  double min_window_s = 20.0;
  // The first trial of every scenario at these frequencies also records reference and angle.
  std::vector<double> response_frequencies_hz = {0.05, 0.5, 5};
  int jobs = 2;  // worker threads
};

// The measured window of a trial at `frequency_hz`, in seconds.
double MeasuredWindow(const CampaignOptions& options, double frequency_hz);

// One coordinate-descent run of tuning.xml (Algorithm 1, metric (5)).
struct TuningRun {
  std::string name;        // "full_range", "subrange_15"
  std::string references;  // "" (the graph's: the full range) or the one reference of a subrange
  std::string trace_file;  // relative to the output directory
  double kp = 0.0;         // the best gains, as the tuner hands them to the PID at the end
  double ki = 0.0;
  double kd = 0.0;
  double wall_s = 0.0;
};

struct Scenario {
  Variant variant;
  Tuning tuning;
  Gains gains;
};

struct TrialResult {
  std::size_t scenario = 0;  // index into CampaignResult::scenarios
  double frequency_hz = 0.0;
  int trial = 0;  // from 1
  std::uint64_t seed = 0;
  double error_deg = 0.0;          // metric (7) over the measured window
  std::string response_directory;  // relative to the output directory; empty: not recorded
  double wall_s = 0.0;
};

struct CampaignResult {
  std::vector<TuningRun> tunings;   // full range first, then the subranges in order
  std::vector<Scenario> scenarios;  // manual x variants, then automatic x variants
  std::vector<TrialResult> trials;  // by scenario, frequency, trial
  double tuning_wall_s = 0.0;
  double trials_wall_s = 0.0;
};

// Called after each finished run, one call at a time: "tuning" or "trials", done of total.
using Progress = campaign::Progress;

// Runs the four tunings, then every trial, on options.jobs threads. Throws std::runtime_error
// with the reason (a graph that does not load, a run that fails) naming the run.
CampaignResult RunCampaign(const internal::PluginCatalog& plugins, const CampaignOptions& options,
                           const Progress& progress);

// Table III's layout in markdown (frequency rows; {manual, automatic} x variants columns,
// "median (p25, p75)"), followed by Table II's (the gains) and how the numbers were made.
std::string FormatTable(const CampaignResult& result, const CampaignOptions& options);
// Writes results.csv (one row per trial), tunings.csv and table.md into the output directory.
void WriteOutputs(const CampaignResult& result, const CampaignOptions& options);

}  // namespace plexus::pneunet_campaign
