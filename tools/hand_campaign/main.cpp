// hand_campaign: the hand paper's experiments in simulation (README.md).
#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "campaign.h"
#include "command_line.h"

namespace {

using plexus::cli::kExitOk;
using plexus::cli::OptionSpec;
namespace hand = plexus::hand_campaign;

std::vector<std::string> SplitNames(const std::string& text) {
  std::vector<std::string> names;
  std::stringstream stream(text);
  for (std::string item; std::getline(stream, item, ',');) names.push_back(item);
  return names;
}

int Run(int argc, char** argv) {
  const std::vector<OptionSpec> options = {
      {"placements", "NAME,...", "palm_down, upright, on_edge (default all three)"},
      {"repetitions", "N", "seeds per placement (default 5)"},
      {"short-duration", "S", "Tables 1-2's window (default 70)"},
      {"long-duration", "S", "each estimation run's length, Fig. 3(b)'s window (default 500)"},
      {"disturbance", "UT", "the field added on r_1 from 20 s for 10 s (default 30; 0: none)"},
      {"quick", "", "one placement, two seeds, 10 s and 20 s: the pipeline in a few seconds"},
      {"no-tracking", "", "leave out the tracking cases"},
      {"jobs", "N", "worker threads (default 2)"},
      {"config-dir", "DIR", "the hand's graphs (default " PLEXUS_HAND_CONFIG_DIR ")"},
      {"output-dir", "DIR",
       "where results.csv, table.md and runs/ go (default out/hand_campaign)"}};
  plexus::campaign::CommandLine line(
      "hand_campaign", argc, argv, options, "hand_campaign [options]",
      "Reproduces the hand paper's experiments in simulation: Test Rows 1 and 2 (the MEKF and "
      "the BNO055's\nfusion against the truth per placement and seed, with and without "
      "plausibility checks) and\nthe tracking cases of Figs. 5-6 with and without anti-windup; "
      "writes results.csv, table.md and\nthe recordings under runs/.");
  if (const std::optional<int> done = line.Finished()) return *done;
  hand::CampaignOptions settings;
  if (line.Value("quick")) {
    settings.placements = {"palm_down"};
    settings.repetitions = 2;
    settings.short_s = 10;
    settings.long_s = 20;
  }
  settings.config_directory = line.Value("config-dir").value_or(PLEXUS_HAND_CONFIG_DIR);
  settings.output_directory = line.Value("output-dir").value_or("out/hand_campaign");
  settings.tracking = !line.Value("no-tracking");
  if (const auto text = line.Value("placements")) settings.placements = SplitNames(*text);
  line.Integer("repetitions", settings.repetitions, 1, 100);
  line.Real("short-duration", settings.short_s);
  line.Real("long-duration", settings.long_s);
  line.Real("disturbance", settings.disturbance_ut);
  line.Integer("jobs", settings.jobs, 1, 64);
  if (const std::optional<int> bad = line.Invalid()) return *bad;

  hand::CampaignResult result;
  const int code = plexus::campaign::RunWithPlugins(
      "hand_campaign", [&](const plexus::internal::PluginCatalog& catalog) {
        try {
          result = hand::RunCampaign(catalog, settings,
                                     plexus::campaign::ProgressOnStderr("hand_campaign"));
          hand::WriteOutputs(result, settings);
        } catch (const std::invalid_argument& e) {
          return line.Bad(e.what());  // the settings, refused by the campaign
        }
        return kExitOk;
      });
  if (code != kExitOk) return code;
  std::fprintf(stderr,
               "hand_campaign: %zu runs (%.0f s of simulated time) in %.2f s on %d workers\n",
               result.estimations.size() + result.tracking.size() + result.all_dofs.size(),
               result.simulated_s, result.wall_s, settings.jobs);
  std::cout << "results: " << settings.output_directory << "/{table.md,results.csv,runs/}\n";
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return Run(argc, argv); }
