// pneunet_campaign: Table III of the PneuNet study in simulation (README.md).
#include <cstdio>
#include <iostream>

#include "campaign.h"
#include "command_line.h"

namespace {

using plexus::cli::kExitOk;
using plexus::cli::OptionSpec;
namespace campaign = plexus::pneunet_campaign;

int Run(int argc, char** argv) {
  const campaign::CampaignOptions defaults;
  const std::vector<OptionSpec> options = {
      {"trials", "N", "trials per controller and frequency (default 25)"},
      {"frequencies", "F,F,...", "reference frequencies in Hz (default 0.05,0.1,0.2,0.5,1,2,5)"},
      {"offset", "DEG", "offset of the sinusoidal reference (default 45)"},
      {"amplitude", "DEG", "amplitude of the sinusoidal reference (default 30)"},
      {"lead-in", "S", "seconds of each trial left out of the metric (default 5)"},
      {"first-seed", "N", "seed of trial 1; trial k has seed N + k - 1 (default 1)"},
      {"responses", "F,F,...",
       "frequencies whose first trials record their response "
       "(default 0.05,0.5,5)"},
      {"jobs", "N", "worker threads (default 2)"},
      {"config-dir", "DIR", "the PneuNet graphs (default " PLEXUS_PNEUNET_CONFIG_DIR ")"},
      {"output-dir", "DIR",
       "where results.csv, table.md, tuning/ and responses/ go "
       "(default out/pneunet_campaign)"}};
  plexus::campaign::CommandLine line(
      "pneunet_campaign", argc, argv, options, "pneunet_campaign [options]",
      "Reproduces Table III of the PneuNet study in simulation: tunes the PID on the full range "
      "and\neach subrange, then runs every controller at every frequency, trial after trial, "
      "and writes\nresults.csv, tunings.csv, table.md and the tuning traces.");
  if (const std::optional<int> done = line.Finished()) return *done;
  campaign::CampaignOptions settings = defaults;
  settings.config_directory = line.Value("config-dir").value_or(PLEXUS_PNEUNET_CONFIG_DIR);
  settings.output_directory = line.Value("output-dir").value_or("out/pneunet_campaign");
  line.Integer("trials", settings.trials);
  line.Integer("first-seed", settings.first_seed);
  line.Integer("jobs", settings.jobs);
  line.Real("offset", settings.offset_deg);
  line.Real("amplitude", settings.amplitude_deg);
  line.Real("lead-in", settings.lead_in_s);
  line.Numbers("frequencies", settings.frequencies_hz);
  line.Numbers("responses", settings.response_frequencies_hz);
  if (const std::optional<int> bad = line.Invalid()) return *bad;

  campaign::CampaignResult result;
  const int code = plexus::campaign::RunWithPlugins(
      "pneunet_campaign", [&](const plexus::internal::PluginCatalog& catalog) {
        result = campaign::RunCampaign(catalog, settings,
                                       plexus::campaign::ProgressOnStderr("pneunet_campaign"));
        campaign::WriteOutputs(result, settings);
        return kExitOk;
      });
  if (code != kExitOk) return code;

  double trial_seconds = 0.0;
  for (const campaign::TrialResult& trial : result.trials) trial_seconds += trial.wall_s;
  const auto trials = static_cast<double>(result.trials.size());
  std::fprintf(stderr,
               "pneunet_campaign: %zu tunings in %.2f s; %zu trials in %.2f s on %d workers "
               "(%.1f trials/s, %.1f ms per trial)\n",
               result.tunings.size(), result.tuning_wall_s, result.trials.size(),
               result.trials_wall_s, settings.jobs, trials / result.trials_wall_s,
               1e3 * trial_seconds / trials);
  std::cout << "results: " << settings.output_directory << "/{table.md,results.csv,tunings.csv,"
            << "tuning/,responses/}\n";
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return Run(argc, argv); }
