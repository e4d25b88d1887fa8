// hand_campaign: the hand paper's experiments in simulation (README.md).
#include <cstdio>
#include <exception>
#include <iostream>
#include <sstream>

#include "campaign.h"
#include "cli/arguments.h"
#include "log_service.h"

namespace {

using plexus::cli::kExitBadArguments;
using plexus::cli::kExitFailed;
using plexus::cli::kExitOk;
using plexus::cli::OptionSpec;
namespace hand = plexus::hand_campaign;

std::vector<std::string> SplitNames(const std::string& text) {
  std::vector<std::string> names;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) names.push_back(item);
  return names;
}

void ReportProgress(const std::string& stage, std::size_t done, std::size_t total) {
  plexus::campaign::PrintProgress("hand_campaign", stage, done, total);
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
  const auto parsed =
      plexus::cli::ParseArguments(std::vector<std::string>(argv + 1, argv + argc), options);
  const auto bad = [](const std::string& why) {
    std::cerr << "hand_campaign: " << why << "\n";
    return kExitBadArguments;
  };
  if (!parsed.ok()) return bad(parsed.message());
  if (parsed->help) {
    std::cout << plexus::cli::FormatHelp(
        "hand_campaign [options]",
        "Reproduces the hand paper's experiments in simulation: Test Rows 1 and 2 (the MEKF and "
        "the BNO055's\nfusion against the truth per placement and seed, with and without "
        "plausibility checks) and\nthe tracking cases of Figs. 5-6 with and without anti-windup; "
        "writes results.csv, table.md and\nthe recordings under runs/.",
        options);
    return kExitOk;
  }
  if (!parsed->positionals.empty()) return bad("takes no positional arguments");
  hand::CampaignOptions settings;
  if (parsed->Has("quick")) {
    settings.placements = {"palm_down"};
    settings.repetitions = 2;
    settings.short_s = 10;
    settings.long_s = 20;
  }
  settings.config_directory = parsed->Value("config-dir").value_or(PLEXUS_HAND_CONFIG_DIR);
  settings.output_directory = parsed->Value("output-dir").value_or("out/hand_campaign");
  settings.tracking = !parsed->Has("no-tracking");
  if (const auto text = parsed->Value("placements")) settings.placements = SplitNames(*text);
  const auto real = [&](const char* name, double& into) {
    if (const auto text = parsed->Value(name)) {
      const auto value = plexus::cli::ParseDouble(*text);
      if (!value) return false;
      into = *value;
    }
    return true;
  };
  const auto integer = [&](const char* name, int& into) {
    if (const auto text = parsed->Value(name)) {
      const auto value = plexus::cli::ParseInteger(*text);
      if (!value || *value < 1 || *value > 100) return false;
      into = static_cast<int>(*value);
    }
    return true;
  };
  for (const auto& [name, ok] :
       {std::pair{"repetitions", integer("repetitions", settings.repetitions)},
        std::pair{"short-duration", real("short-duration", settings.short_s)},
        std::pair{"long-duration", real("long-duration", settings.long_s)},
        std::pair{"disturbance", real("disturbance", settings.disturbance_ut)},
        std::pair{"jobs", integer("jobs", settings.jobs)}}) {
    if (!ok) return bad(std::string("--") + name + " " + *parsed->Value(name) + " is not valid");
  }

  plexus::internal::PluginCatalog catalog;
  catalog.LoadAll();
  // The progress lines are the output; component logs only when something went wrong.
  plexus::internal::LogService::SetMinimumLevel(plexus::LogLevel::kWarn);
  plexus::internal::LogService::Start();
  hand::CampaignResult result;
  try {
    result = hand::RunCampaign(catalog, settings, ReportProgress);
    hand::WriteOutputs(result, settings);
  } catch (const std::invalid_argument& e) {
    plexus::internal::LogService::Stop();
    return bad(e.what());
  } catch (const std::exception& e) {
    plexus::internal::LogService::Stop();
    std::cerr << "hand_campaign: " << e.what() << "\n";
    return kExitFailed;
  }
  plexus::internal::LogService::Stop();
  std::fprintf(stderr,
               "hand_campaign: %zu runs (%.0f s of simulated time) in %.2f s on %d workers\n",
               result.estimations.size() + result.tracking.size(), result.simulated_s,
               result.wall_s, settings.jobs);
  std::cout << "results: " << settings.output_directory << "/{table.md,results.csv,runs/}\n";
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return Run(argc, argv); }
