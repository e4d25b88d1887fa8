// pneunet_campaign: Table III of the PneuNet study in simulation (README.md).
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <utility>

#include "campaign.h"
#include "cli/arguments.h"
#include "log_service.h"

namespace {

using plexus::cli::kExitBadArguments;
using plexus::cli::kExitFailed;
using plexus::cli::kExitOk;
using plexus::cli::OptionSpec;
namespace campaign = plexus::pneunet_campaign;

std::optional<std::vector<double>> ParseNumbers(const std::string& text) {
  std::vector<double> values;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    const auto value = plexus::cli::ParseDouble(item);
    if (!value) return std::nullopt;
    values.push_back(*value);
  }
  return values;
}

void ReportProgress(const std::string& stage, std::size_t done, std::size_t total) {
  plexus::campaign::PrintProgress("pneunet_campaign", stage, done, total);
}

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
  std::vector<std::string> arguments(argv + 1, argv + argc);
  const auto parsed = plexus::cli::ParseArguments(arguments, options);
  const auto bad = [](const std::string& why) {
    std::cerr << "pneunet_campaign: " << why << "\n";
    return kExitBadArguments;
  };
  if (!parsed.ok()) return bad(parsed.message());
  if (parsed->help) {
    std::cout << plexus::cli::FormatHelp(
        "pneunet_campaign [options]",
        "Reproduces Table III of the PneuNet study in simulation: tunes the PID on the full range "
        "and\neach subrange, then runs every controller at every frequency, trial after trial, "
        "and writes\nresults.csv, tunings.csv, table.md and the tuning traces.",
        options);
    return kExitOk;
  }
  if (!parsed->positionals.empty()) return bad("takes no positional arguments");
  campaign::CampaignOptions settings = defaults;
  settings.config_directory = parsed->Value("config-dir").value_or(PLEXUS_PNEUNET_CONFIG_DIR);
  settings.output_directory = parsed->Value("output-dir").value_or("out/pneunet_campaign");
  const auto integer = [&](const char* name, auto& into) {
    if (const auto text = parsed->Value(name)) {
      using Target = std::remove_reference_t<decltype(into)>;
      const auto value = plexus::cli::ParseInteger(*text);
      // Out of the target's range is as wrong as not a number (--trials 4294967297 is not 1).
      if (!value || !std::in_range<Target>(*value)) return false;
      into = static_cast<Target>(*value);
    }
    return true;
  };
  const auto real = [&](const char* name, double& into) {
    if (const auto text = parsed->Value(name)) {
      const auto value = plexus::cli::ParseDouble(*text);
      if (!value) return false;
      into = *value;
    }
    return true;
  };
  const auto list = [&](const char* name, std::vector<double>& into) {
    if (const auto text = parsed->Value(name)) {
      const auto values = ParseNumbers(*text);
      if (!values) return false;
      into = *values;
    }
    return true;
  };
  for (const auto& [name, ok] :
       {std::pair{"trials", integer("trials", settings.trials)},
        std::pair{"first-seed", integer("first-seed", settings.first_seed)},
        std::pair{"jobs", integer("jobs", settings.jobs)},
        std::pair{"offset", real("offset", settings.offset_deg)},
        std::pair{"amplitude", real("amplitude", settings.amplitude_deg)},
        std::pair{"lead-in", real("lead-in", settings.lead_in_s)},
        std::pair{"frequencies", list("frequencies", settings.frequencies_hz)},
        std::pair{"responses", list("responses", settings.response_frequencies_hz)}}) {
    if (!ok) return bad(std::string("--") + name + " " + *parsed->Value(name) + " is not valid");
  }

  plexus::internal::PluginCatalog catalog;
  catalog.LoadAll();
  // The progress lines are the output; component logs only when something went wrong.
  plexus::internal::LogService::SetMinimumLevel(plexus::LogLevel::kWarn);
  plexus::internal::LogService::Start();
  campaign::CampaignResult result;
  try {
    result = campaign::RunCampaign(catalog, settings, ReportProgress);
    campaign::WriteOutputs(result, settings);
  } catch (const std::exception& e) {
    plexus::internal::LogService::Stop();
    std::cerr << "pneunet_campaign: " << e.what() << "\n";
    return kExitFailed;
  }
  plexus::internal::LogService::Stop();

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
