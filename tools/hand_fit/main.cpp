// plexus_hand_fit: fits hand/TrackingControl's angle-pressure feedforward from a quasi-static
// sweep of the simulated hand (lockstep) or a recorded one, and writes it as a graph include file
// (README.md).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "cli/arguments.h"
#include "log_service.h"
#include "sweep.h"
#include "testrun/assertions.h"

namespace {

using plexus::cli::kExitBadArguments;
using plexus::cli::kExitFailed;
using plexus::cli::kExitOk;
using plexus::cli::OptionSpec;

int Run(int argc, char** argv) {
  const std::vector<OptionSpec> options = {
      {"output", "FILE",
       "the include file to write (default configs/hand/tracking_controller.xml)"},
      {"csv", "FILE",
       "a recorded sweep (dof,pressure_pa,up_rad,down_rad) instead of the simulation"},
      {"graph", "FILE", "the sweep graph (default configs/hand/sweep.xml)"},
      {"step", "PA", "between pressure levels (default 5000)"},
      {"max", "PA", "highest level (default 200000)"},
      {"hold", "S", "time at each level (default 0.5)"},
      {"min-rise", "RAD", "least rise of the angle between kept points (default 0.001)"},
      {"jobs", "N", "parallel runs (default 2)"}};
  const auto parsed =
      plexus::cli::ParseArguments(std::vector<std::string>(argv + 1, argv + argc), options);
  const auto bad = [](const std::string& why) {
    std::cerr << "plexus_hand_fit: " << why << "\n";
    return kExitBadArguments;
  };
  if (!parsed.ok()) return bad(parsed.message());
  if (parsed->help) {
    std::cout << plexus::cli::FormatHelp(
        "plexus_hand_fit [--output FILE] [--csv FILE | --step PA --max PA --hold S]",
        "Sweeps each DOF of the simulated hand quasi-statically up and down (or reads a\n"
        "recorded sweep), fits the mean curve and writes hand/TrackingControl with it.",
        options);
    return kExitOk;
  }
  plexus::hand_fit::SweepSettings settings{.graph =
                                               std::string(PLEXUS_HAND_CONFIG_DIR) + "/sweep.xml"};
  std::string output = std::string(PLEXUS_HAND_CONFIG_DIR) + "/tracking_controller.xml";
  double min_rise = 1e-3;
  if (auto v = parsed->Value("output")) output = *v;
  if (auto v = parsed->Value("graph")) settings.graph = *v;
  for (auto [name, target] :
       {std::pair{"step", &settings.step_pa}, std::pair{"max", &settings.max_pa},
        std::pair{"hold", &settings.hold_s}, std::pair{"min-rise", &min_rise}}) {
    if (auto text = parsed->Value(name)) {
      const std::optional<double> value = plexus::cli::ParseDouble(*text);
      if (!value) return bad("--" + std::string(name) + " needs a number");
      *target = *value;
    }
  }
  if (auto text = parsed->Value("jobs")) {
    const auto value = plexus::cli::ParseInteger(*text);
    if (!value || *value < 1 || *value > 64) return bad("--jobs needs an integer in [1, 64]");
    settings.jobs = static_cast<int>(*value);
  }

  try {
    plexus::hand_fit::Sweeps sweeps;
    std::string origin;
    if (auto csv = parsed->Value("csv")) {
      sweeps = plexus::hand_fit::ReadSweeps(*csv);
      origin = "the recorded sweep " + std::filesystem::path(*csv).filename().string();
    } else {
      plexus::internal::PluginCatalog catalog;
      catalog.LoadAll();
      plexus::internal::LogService::SetMinimumLevel(plexus::LogLevel::kWarn);
      plexus::internal::LogService::Start();
      sweeps = plexus::hand_fit::RunSweeps(catalog, settings);
      plexus::internal::LogService::Stop();
      origin = "lockstep sweeps of " + std::filesystem::path(settings.graph).filename().string() +
               ", levels every " + plexus::testrun::FormatNumber(settings.step_pa) + " Pa to " +
               plexus::testrun::FormatNumber(settings.max_pa) + " Pa, " +
               plexus::testrun::FormatNumber(settings.hold_s) + " s each";
    }
    const auto tables = plexus::hand_fit::Fit(sweeps, min_rise);
    std::ofstream out(output);
    out << plexus::hand_fit::ControllerInclude(tables, origin);
    if (!out.flush()) throw std::runtime_error(output + ": cannot be written");
    for (std::size_t dof = 0; dof < plexus::hand::kDofCount; ++dof) {
      std::cout << plexus::hand::kDofs[dof].name << " points " << tables[dof].angles_rad.size()
                << " angles " << tables[dof].angles_rad.front() << " .. "
                << tables[dof].angles_rad.back() << " rad\n";
    }
    std::cout << "wrote " << output << "\n";
  } catch (const std::invalid_argument& e) {
    return bad(e.what());
  } catch (const std::exception& e) {
    std::cerr << "plexus_hand_fit: " << e.what() << "\n";
    return kExitFailed;
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return Run(argc, argv); }
