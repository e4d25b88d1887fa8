#include "campaign.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "runs.h"
#include "statistics.h"
#include "testrun/assertions.h"
#include "testrun/runner.h"

namespace plexus::pneunet_campaign {

namespace {

using campaign::DescribeErrors;
using campaign::ForEachInParallel;
using campaign::SecondsSince;
using testrun::FormatNumber;
namespace fs = std::filesystem;

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// The tuner ends its run when the search stops; the duration only bounds a search that would not.
// tuning.xml's own bound is 1 + 2 n N = 601 experiments of 23 s (full range), 13 823 s.
constexpr double kTuningBackstopS = 100'000.0;

std::string Join(const std::vector<double>& values, const char* separator) {
  std::string text;
  for (const double value : values) text += (text.empty() ? "" : separator) + FormatNumber(value);
  return text;
}

std::vector<double> ParseList(const std::string& text, const std::string& what) {
  std::vector<double> values;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    char* end = nullptr;
    values.push_back(std::strtod(item.c_str(), &end));
    const auto used = static_cast<std::size_t>(end - item.c_str());
    if (used == 0 || item.find_first_not_of(" \t", used) != std::string::npos) {
      throw std::runtime_error(what + ": \"" + text + "\" is not a list of numbers");
    }
  }
  return values;
}

std::string GraphPath(const CampaignOptions& options, const std::string& file) {
  return (fs::path(options.config_directory) / file).string();
}

// The controller's gains as the variant's graph sets them: Table II's manual gains.
Gains ManualGains(const CampaignOptions& options, Variant variant) {
  const std::string graph = GraphPath(options, GraphFileOf(variant));
  const std::string suffix = variant == Variant::kOrdinary ? "" : "_schedule";
  const auto read = [&](const char* gain) {
    const std::string parameter = gain + suffix;
    return ParseList(campaign::GraphParameter(graph, "controller", parameter),
                     graph + ": " + parameter);
  };
  return {.kp = read("kp"), .ki = read("ki"), .kd = read("kd")};
}

// The midpoints of the schedules' subranges, where the study tunes each (15, 45, 75 deg); the
// piecewise and fuzzy graphs must divide the range alike, since one tuning serves both.
std::vector<double> SubrangeReferences(const CampaignOptions& options) {
  std::vector<double> bounds;
  for (const Variant variant : {Variant::kPiecewise, Variant::kFuzzy}) {
    const std::string graph = GraphPath(options, GraphFileOf(variant));
    const std::vector<double> these =
        ParseList(campaign::GraphParameter(graph, "controller", "schedule_bounds"),
                  graph + ": schedule_bounds");
    if (!bounds.empty() && these != bounds) {
      throw std::runtime_error("the piecewise and fuzzy graphs have different schedule_bounds (" +
                               Join(bounds, ", ") + " and " + Join(these, ", ") + ")");
    }
    bounds = these;
  }
  std::vector<double> midpoints;
  for (std::size_t i = 0; i + 1 < bounds.size(); ++i) {
    midpoints.push_back((bounds[i] + bounds[i + 1]) / 2);
  }
  return midpoints;
}

void RunTuning(const internal::PluginCatalog& plugins, const CampaignOptions& options,
               TuningRun& run) {
  const auto start = std::chrono::steady_clock::now();
  const std::string graph = GraphPath(options, "tuning.xml");
  testrun::TestSpec test{.name = "tuning " + run.name,
                         .file = graph,
                         .graph_file = graph,
                         .duration_s = kTuningBackstopS};
  // The gains the tuner holds on its output once the search stopped: the best ones.
  for (const char* gain : {"kp", "ki", "kd"}) {
    testrun::AssertionSpec held;
    held.kind = testrun::AssertionKind::kValue;
    held.topic = "gains";
    held.field = gain;
    held.at_s = kTuningBackstopS;
    held.tolerance = kInfinity;
    test.assertions.push_back(held);
  }
  testrun::RunSettings settings{.overrides = {"tuner.trace_file=" + run.trace_file},
                                .output_directory = options.output_directory};
  if (!run.references.empty()) settings.overrides.push_back("tuner.references=" + run.references);
  const testrun::TestOutcome outcome = testrun::RunTest(test, plugins, settings);
  if (!outcome.errors.empty()) {
    throw std::runtime_error("tuning " + run.name + " failed:" + DescribeErrors(outcome.errors));
  }
  for (const testrun::AssertionResult& result : outcome.results) {
    if (std::isnan(result.measured)) {
      throw std::runtime_error("tuning " + run.name + ": the tuner wrote no gains");
    }
  }
  run.kp = outcome.results[0].measured;
  run.ki = outcome.results[1].measured;
  run.kd = outcome.results[2].measured;
  run.wall_s = SecondsSince(start);
}

Gains AutomaticGains(Variant variant, const std::vector<TuningRun>& tunings) {
  Gains gains;
  const auto add = [&](const TuningRun& run) {
    gains.kp.push_back(run.kp);
    gains.ki.push_back(run.ki);
    gains.kd.push_back(run.kd);
  };
  if (variant == Variant::kOrdinary) {
    add(tunings.front());
  } else {
    std::for_each(tunings.begin() + 1, tunings.end(), add);
  }
  return gains;
}

std::vector<std::string> GainOverrides(const Scenario& scenario) {
  const bool scheduled = scenario.variant != Variant::kOrdinary;
  std::vector<std::string> overrides;
  const auto set = [&](const char* gain, const std::vector<double>& values) {
    overrides.push_back("controller." + std::string(gain) + (scheduled ? "_schedule=" : "=") +
                        Join(values, ", "));
  };
  set("kp", scenario.gains.kp);
  set("ki", scenario.gains.ki);
  set("kd", scenario.gains.kd);
  return overrides;
}

bool RecordsResponse(const CampaignOptions& options, double frequency_hz, int trial) {
  return trial == 1 &&
         std::any_of(options.response_frequencies_hz.begin(), options.response_frequencies_hz.end(),
                     [&](double f) { return std::abs(f - frequency_hz) < 1e-9; });
}

void RunTrial(const internal::PluginCatalog& plugins, const CampaignOptions& options,
              const Scenario& scenario, TrialResult& trial) {
  const auto start = std::chrono::steady_clock::now();
  const std::string graph = GraphPath(options, GraphFileOf(scenario.variant));
  const std::string name =
      std::string(VariantName(scenario.variant)) + " PID, " + TuningName(scenario.tuning) +
      " gains, " + FormatNumber(trial.frequency_hz) + " Hz, trial " + std::to_string(trial.trial);
  testrun::TestSpec test{
      .name = name,
      .file = graph,
      .graph_file = graph,
      .duration_s = options.lead_in_s + MeasuredWindow(options, trial.frequency_hz),
      .seed = trial.seed};
  // Metric (7): mean |theta_r - theta| with theta the calibrated sensor angle, as on the rig.
  testrun::AssertionSpec error;
  error.kind = testrun::AssertionKind::kError;
  error.topic = "angle";
  error.field = "value";
  error.reference_topic = "reference";
  error.reference_field = "value";
  error.metric = testrun::ErrorMetric::kMeanAbsolute;
  error.from_s = options.lead_in_s;
  error.max_error = kInfinity;
  test.assertions.push_back(error);

  testrun::RunSettings settings{.overrides = {
                                    "reference.frequency=" + FormatNumber(trial.frequency_hz),
                                    "reference.offset=" + FormatNumber(options.offset_deg),
                                    "reference.amplitude=" + FormatNumber(options.amplitude_deg),
                                }};
  for (std::string& gain : GainOverrides(scenario)) settings.overrides.push_back(std::move(gain));
  if (RecordsResponse(options, trial.frequency_hz, trial.trial)) {
    trial.response_directory = "responses/" + std::string(VariantName(scenario.variant)) + "_" +
                               TuningName(scenario.tuning) + "_" +
                               FormatNumber(trial.frequency_hz) + "hz";
    settings.output_directory =
        (fs::path(options.output_directory) / trial.response_directory).string();
  } else {
    test.removals.push_back({.component = "recorder"});
  }
  const testrun::TestOutcome outcome = testrun::RunTest(test, plugins, settings);
  if (!outcome.errors.empty()) {
    throw std::runtime_error(name + " failed:" + DescribeErrors(outcome.errors));
  }
  trial.error_deg = outcome.results.at(0).measured;
  if (std::isnan(trial.error_deg)) {
    throw std::runtime_error(name + ": nothing to measure (" + outcome.results[0].measurement +
                             ")");
  }
  trial.wall_s = SecondsSince(start);
}

void Check(const CampaignOptions& options) {
  const auto refuse = [](const std::string& why) { throw std::invalid_argument(why); };
  if (options.trials < 1) refuse("trials must be at least 1");
  if (options.frequencies_hz.empty()) refuse("no frequencies");
  for (const double f : options.frequencies_hz) {
    if (!(f > 0.0 && std::isfinite(f))) refuse("frequency " + FormatNumber(f) + " is not > 0");
  }
  if (!(options.lead_in_s >= 0.0)) refuse("the lead-in must be >= 0 s");
  if (options.min_periods < 1) refuse("at least one period must be measured");
  if (options.jobs < 1 || options.jobs > 64) refuse("jobs must be from 1 to 64");
}

}  // namespace

namespace {

// One row per variant, in the order of the enum.
struct VariantNames {
  const char* name;   // as in results.csv
  const char* title;  // as in Table III
  const char* graph;  // in the config directory
};
constexpr VariantNames kVariantNames[] = {
    {"ordinary", "Ordinary PID", "pid.xml"},
    {"piecewise", "Piecewise PID", "piecewise_pid.xml"},
    {"fuzzy", "Fuzzy PID", "fuzzy_pid.xml"},
};
static_assert(std::size(kVariantNames) == std::size(kVariants));

const VariantNames& NamesOf(Variant variant) {
  return kVariantNames[static_cast<std::size_t>(variant)];
}

}  // namespace

const char* VariantName(Variant variant) { return NamesOf(variant).name; }
const char* VariantTitle(Variant variant) { return NamesOf(variant).title; }
const char* GraphFileOf(Variant variant) { return NamesOf(variant).graph; }

const char* TuningName(Tuning tuning) { return tuning == Tuning::kManual ? "manual" : "automatic"; }

double MeasuredWindow(const CampaignOptions& options, double frequency_hz) {
  const double periods =
      std::ceil(std::max<double>(options.min_periods, options.min_window_s * frequency_hz) - 1e-9);
  return periods / frequency_hz;
}

CampaignResult RunCampaign(const internal::PluginCatalog& plugins, const CampaignOptions& options,
                           const Progress& progress) {
  Check(options);
  fs::create_directories(options.output_directory);
  CampaignResult result;
  result.tunings.push_back({.name = "full_range", .trace_file = "tuning/full_range.csv"});
  for (const double reference : SubrangeReferences(options)) {
    const std::string name = "subrange_" + FormatNumber(reference);
    result.tunings.push_back({.name = name,
                              .references = FormatNumber(reference),
                              .trace_file = "tuning/" + name + ".csv"});
  }
  auto start = std::chrono::steady_clock::now();
  ForEachInParallel(result.tunings.size(), options.jobs, "tuning", progress,
                    [&](std::size_t i) { RunTuning(plugins, options, result.tunings[i]); });
  result.tuning_wall_s = SecondsSince(start);

  for (const Tuning tuning : kTunings) {
    for (const Variant variant : kVariants) {
      Gains gains = tuning == Tuning::kManual ? ManualGains(options, variant)
                                              : AutomaticGains(variant, result.tunings);
      if (variant != Variant::kOrdinary && gains.kp.size() != result.tunings.size() - 1) {
        throw std::runtime_error(std::string(GraphFileOf(variant)) + " has " +
                                 std::to_string(gains.kp.size()) + " gains per schedule but " +
                                 std::to_string(result.tunings.size() - 1) + " subranges");
      }
      result.scenarios.push_back({.variant = variant, .tuning = tuning, .gains = std::move(gains)});
    }
  }
  for (std::size_t s = 0; s < result.scenarios.size(); ++s) {
    for (const double frequency : options.frequencies_hz) {
      for (int trial = 1; trial <= options.trials; ++trial) {
        result.trials.push_back(
            {.scenario = s,
             .frequency_hz = frequency,
             .trial = trial,
             .seed = options.first_seed + static_cast<std::uint64_t>(trial - 1)});
      }
    }
  }
  start = std::chrono::steady_clock::now();
  ForEachInParallel(result.trials.size(), options.jobs, "trials", progress, [&](std::size_t i) {
    TrialResult& trial = result.trials[i];
    RunTrial(plugins, options, result.scenarios[trial.scenario], trial);
  });
  result.trials_wall_s = SecondsSince(start);
  return result;
}

std::string FormatTable(const CampaignResult& result, const CampaignOptions& options) {
  const auto cell = [](double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%.2f", value);
    return std::string(text);
  };
  std::ostringstream out;
  out << "# PneuNet campaign: Table III in simulation\n\n"
      << "Metric (7), mean |theta_r - theta| in degrees, as median (25th, 75th percentile) over "
      << options.trials << " trials; the lowest median of each row in bold.\n\n| Frequency (Hz) |";
  for (const Scenario& scenario : result.scenarios) {
    out << " " << (scenario.tuning == Tuning::kManual ? "Manual" : "Automatic") << ": "
        << VariantTitle(scenario.variant) << " |";
  }
  out << "\n|---|";
  for (std::size_t s = 0; s < result.scenarios.size(); ++s) out << "---|";
  out << "\n";
  for (const double frequency : options.frequencies_hz) {
    std::vector<Summary> row;
    for (std::size_t s = 0; s < result.scenarios.size(); ++s) {
      std::vector<double> errors;
      for (const TrialResult& trial : result.trials) {
        if (trial.scenario == s && trial.frequency_hz == frequency) {
          errors.push_back(trial.error_deg);
        }
      }
      row.push_back(Summarize(errors));
    }
    const double best =
        std::min_element(row.begin(), row.end(), [](const Summary& a, const Summary& b) {
          return a.median < b.median;
        })->median;
    out << "| " << FormatNumber(frequency) << " |";
    for (const Summary& summary : row) {
      const std::string median = cell(summary.median);
      const bool bold = cell(best) == median;
      out << " " << (bold ? "**" + median + "**" : median) << " (" << cell(summary.p25) << ", "
          << cell(summary.p75) << ") |";
    }
    out << "\n";
  }
  out << "\n## Gains (Table II)\n\n"
      << "Manual: as the graphs set them. Automatic: the best gains of std/CoordinateDescentTuner "
         "on tuning.xml (metric (5)), the full range for the ordinary PID, each subrange's "
         "midpoint for the schedules.\n\n"
      << "| Tuning run | references (deg) | Kp | Ki | Kd |\n|---|---|---|---|---|\n";
  for (const TuningRun& run : result.tunings) {
    out << "| " << run.name << " | "
        << (run.references.empty() ? "the graph's (full range)" : run.references) << " | "
        << cell(run.kp) << " | " << cell(run.ki) << " | " << cell(run.kd) << " |\n";
  }
  out << "\n| Controller | Kp | Ki | Kd |\n|---|---|---|---|\n";
  for (const Scenario& scenario : result.scenarios) {
    const auto list = [&](const std::vector<double>& values) {
      std::string text;
      for (const double value : values) text += (text.empty() ? "" : ", ") + cell(value);
      return text;
    };
    out << "| " << TuningName(scenario.tuning) << " " << VariantTitle(scenario.variant) << " | "
        << list(scenario.gains.kp) << " | " << list(scenario.gains.ki) << " | "
        << list(scenario.gains.kd) << " |\n";
  }
  out << "\n## How\n\n"
      << "Reference " << FormatNumber(options.offset_deg) << " + "
      << FormatNumber(options.amplitude_deg)
      << " sin(2 pi f t) deg. Each trial is one lockstep run "
      << "of the variant's graph with seed " << options.first_seed << " + trial - 1 (the same "
      << "simulated rig for every controller in a trial); the first "
      << FormatNumber(options.lead_in_s) << " s are a lead-in, then the metric is taken over "
      << "whole periods, at least " << options.min_periods << " and at least "
      << FormatNumber(options.min_window_s) << " s. Percentiles: linear interpolation between "
      << "order statistics (numpy's default), h = (n - 1) p.\n";
  return out.str();
}

void WriteOutputs(const CampaignResult& result, const CampaignOptions& options) {
  const auto write = [&](const std::string& file, const std::string& text) {
    campaign::WriteFile(options.output_directory, file, text);
  };
  std::ostringstream results;
  results
      << "variant,tuning,frequency_hz,trial,seed,error_deg,measured_from_s,measured_to_s,kp,ki,kd,"
         "response_directory\n";
  for (const TrialResult& trial : result.trials) {
    const Scenario& scenario = result.scenarios[trial.scenario];
    results << VariantName(scenario.variant) << "," << TuningName(scenario.tuning) << ","
            << FormatNumber(trial.frequency_hz) << "," << trial.trial << "," << trial.seed << ","
            << FormatNumber(trial.error_deg) << "," << FormatNumber(options.lead_in_s) << ","
            << FormatNumber(options.lead_in_s + MeasuredWindow(options, trial.frequency_hz)) << ","
            << Join(scenario.gains.kp, " ") << "," << Join(scenario.gains.ki, " ") << ","
            << Join(scenario.gains.kd, " ") << "," << trial.response_directory << "\n";
  }
  write("results.csv", results.str());
  std::ostringstream tunings;
  tunings << "name,references,kp,ki,kd,trace_file\n";
  for (const TuningRun& run : result.tunings) {
    tunings << run.name << "," << (run.references.empty() ? "full range" : run.references) << ","
            << FormatNumber(run.kp) << "," << FormatNumber(run.ki) << "," << FormatNumber(run.kd)
            << "," << run.trace_file << "\n";
  }
  write("tunings.csv", tunings.str());
  write("table.md", FormatTable(result, options));
}

}  // namespace plexus::pneunet_campaign
