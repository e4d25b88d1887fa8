// neck_campaign: the soft-neck paper's experiments in simulation (README.md).
#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "campaign.h"
#include "command_line.h"

namespace {

using plexus::cli::kExitOk;
using plexus::cli::OptionSpec;
namespace neck = plexus::neck_campaign;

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
  plexus::campaign::CommandLine line(
      "neck_campaign", argc, argv, options, "neck_campaign [options]",
      "Reproduces the soft-neck paper's experiments in simulation: the motor loops' designs "
      "and step,\nsection 6's open loop and Fig. 14's identification per payload, section "
      "7.3's closed-loop steps\nper payload and orientation; writes results.csv, table.md, "
      "bode.csv, model_steps.csv and the\nrecordings under runs/.");
  if (const std::optional<int> done = line.Finished()) return *done;
  neck::CampaignOptions settings;
  settings.config_directory = line.Value("config-dir").value_or(PLEXUS_NECK_CONFIG_DIR);
  settings.output_directory = line.Value("output-dir").value_or("out/neck_campaign");
  line.Numbers("payloads", settings.payloads_g);
  line.Numbers("orientations", settings.orientations_deg);
  line.Real("step-duration", settings.step_s);
  line.Real("settling-band", settings.settling_band);
  line.Integer("jobs", settings.jobs, 1, 64);
  if (const std::optional<int> bad = line.Invalid()) return *bad;

  neck::CampaignResult result;
  const int code = plexus::campaign::RunWithPlugins(
      "neck_campaign", [&](const plexus::internal::PluginCatalog& catalog) {
        try {
          result = neck::RunCampaign(catalog, settings,
                                     plexus::campaign::ProgressOnStderr("neck_campaign"));
          neck::WriteOutputs(result, settings);
        } catch (const std::invalid_argument& e) {
          return line.Bad(e.what());  // the settings, refused by the campaign
        }
        return kExitOk;
      });
  if (code != kExitOk) return code;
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
