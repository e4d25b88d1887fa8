// neck_campaign: the soft-neck paper's experiments in simulation (README.md).
#include <cstdio>
#include <exception>
#include <iostream>
#include <optional>
#include <sstream>

#include "campaign.h"
#include "cli/arguments.h"
#include "log_service.h"

namespace {

using plexus::cli::kExitBadArguments;
using plexus::cli::kExitFailed;
using plexus::cli::kExitOk;
using plexus::cli::OptionSpec;
namespace neck = plexus::neck_campaign;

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
  plexus::campaign::PrintProgress("neck_campaign", stage, done, total);
}

int Run(int argc, char** argv) {
  const std::vector<OptionSpec> options = {
      {"payloads", "G,G,...", "payloads in g, 0-1000 (default 0,200,400,500,600,800,1000)"},
      {"orientations", "DEG,DEG,...", "orientations of the closed-loop steps (default 0,45,90)"},
      {"step-duration", "S", "length of each closed-loop step run (default 40)"},
      {"settling-band", "FRACTION", "settling band, a fraction of the step (default 0.02)"},
      {"jobs", "N", "worker threads (default 2)"},
      {"config-dir", "DIR", "the neck's graphs (default " PLEXUS_NECK_CONFIG_DIR ")"},
      {"output-dir", "DIR",
       "where results.csv, table.md, bode.csv, model_steps.csv and runs/ go "
       "(default out/neck_campaign)"}};
  const auto parsed =
      plexus::cli::ParseArguments(std::vector<std::string>(argv + 1, argv + argc), options);
  const auto bad = [](const std::string& why) {
    std::cerr << "neck_campaign: " << why << "\n";
    return kExitBadArguments;
  };
  if (!parsed.ok()) return bad(parsed.message());
  if (parsed->help) {
    std::cout << plexus::cli::FormatHelp(
        "neck_campaign [options]",
        "Reproduces the soft-neck paper's experiments in simulation: the motor loops' designs "
        "and step,\nsection 6's open loop and Fig. 14's identification per payload, section "
        "7.3's closed-loop steps\nper payload and orientation; writes results.csv, table.md, "
        "bode.csv, model_steps.csv and the\nrecordings under runs/.",
        options);
    return kExitOk;
  }
  if (!parsed->positionals.empty()) return bad("takes no positional arguments");
  neck::CampaignOptions settings;
  settings.config_directory = parsed->Value("config-dir").value_or(PLEXUS_NECK_CONFIG_DIR);
  settings.output_directory = parsed->Value("output-dir").value_or("out/neck_campaign");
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
  const auto jobs = [&] {
    if (const auto text = parsed->Value("jobs")) {
      const auto value = plexus::cli::ParseInteger(*text);
      if (!value || *value < 1 || *value > 64) return false;
      settings.jobs = static_cast<int>(*value);
    }
    return true;
  };
  for (const auto& [name, ok] :
       {std::pair{"payloads", list("payloads", settings.payloads_g)},
        std::pair{"orientations", list("orientations", settings.orientations_deg)},
        std::pair{"step-duration", real("step-duration", settings.step_s)},
        std::pair{"settling-band", real("settling-band", settings.settling_band)},
        std::pair{"jobs", jobs()}}) {
    if (!ok) return bad(std::string("--") + name + " " + *parsed->Value(name) + " is not valid");
  }

  plexus::internal::PluginCatalog catalog;
  catalog.LoadAll();
  // The progress lines are the output; component logs only when something went wrong.
  plexus::internal::LogService::SetMinimumLevel(plexus::LogLevel::kWarn);
  plexus::internal::LogService::Start();
  neck::CampaignResult result;
  try {
    result = neck::RunCampaign(catalog, settings, ReportProgress);
    neck::WriteOutputs(result, settings);
  } catch (const std::invalid_argument& e) {
    plexus::internal::LogService::Stop();
    return bad(e.what());
  } catch (const std::exception& e) {
    plexus::internal::LogService::Stop();
    std::cerr << "neck_campaign: " << e.what() << "\n";
    return kExitFailed;
  }
  plexus::internal::LogService::Stop();
  double simulated_s = 0.0;
  for (const neck::Run& run : result.runs) simulated_s += run.duration_s;
  std::fprintf(stderr,
               "neck_campaign: %zu runs (%.0f s of simulated time) in %.2f s on %d workers\n",
               result.runs.size(), simulated_s, result.wall_s, settings.jobs);
  std::cout << "results: " << settings.output_directory
            << "/{table.md,results.csv,bode.csv,model_steps.csv,runs/}\n";
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return Run(argc, argv); }
