#include "sweep.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "runs.h"
#include "testrun/runner.h"

namespace plexus::hand_fit {

namespace {

using hand::kDofCount;
using hand::kDofs;

std::string Format(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

std::string List(const std::vector<double>& values) {
  std::string text;
  for (double v : values) text += (text.empty() ? "" : ", ") + Format(v);
  return text;
}

std::optional<std::size_t> DofId(const std::string& name) {
  for (std::size_t dof = 0; dof < kDofCount; ++dof) {
    if (kDofs[dof].name == name) return dof;
  }
  return std::nullopt;
}

// The staircase up 0, step, ..., max and back down, `hold` s a level; the angle sampled 10 ms
// before each level ends.
Sweep RunOne(const internal::PluginCatalog& plugins, const SweepSettings& settings,
             std::size_t dof) {
  Sweep sweep;
  for (double p = 0.0; p <= settings.max_pa + 1e-9; p += settings.step_pa) {
    sweep.pressures_pa.push_back(p);
  }
  const std::size_t levels = sweep.pressures_pa.size();
  const std::string name(kDofs[dof].name);
  testrun::TestSpec test{
      .name = "sweep_" + name, .file = settings.graph, .graph_file = settings.graph};
  test.duration_s = 2.0 * static_cast<double>(levels) * settings.hold_s;
  testrun::DriveSpec drive{.topic = "hand/setpoint/" + name, .field = "value"};
  for (std::size_t k = 0; k < 2 * levels; ++k) {
    const std::size_t level = k < levels ? k : 2 * levels - 1 - k;
    drive.values.push_back(
        {.time_s = static_cast<double>(k) * settings.hold_s, .value = sweep.pressures_pa[level]});
    testrun::AssertionSpec sample;
    sample.kind = testrun::AssertionKind::kValue;
    sample.topic = "hand/true_joint_angles";
    sample.field = "rad[" + std::to_string(dof) + "]";
    sample.at_s = static_cast<double>(k + 1) * settings.hold_s - 0.01;
    sample.tolerance = std::numeric_limits<double>::infinity();
    test.assertions.push_back(sample);
  }
  test.drives.push_back(drive);
  const testrun::TestOutcome outcome =
      testrun::RunTest(test, plugins, testrun::RunSettings{.output_directory = ""});
  if (!outcome.errors.empty()) {
    throw std::runtime_error(test.name + " failed:" + campaign::DescribeErrors(outcome.errors));
  }
  sweep.up_rad.resize(levels);
  sweep.down_rad.resize(levels);
  for (std::size_t k = 0; k < 2 * levels; ++k) {
    const double angle = outcome.results[k].measured;
    if (k < levels) {
      sweep.up_rad[k] = angle;
    } else {
      sweep.down_rad[2 * levels - 1 - k] = angle;
    }
  }
  return sweep;
}

}  // namespace

Sweeps RunSweeps(const internal::PluginCatalog& plugins, const SweepSettings& settings) {
  if (!(settings.step_pa > 0.0) || !(settings.max_pa > settings.step_pa) ||
      !(settings.hold_s > 0.01)) {
    throw std::invalid_argument("--step must be > 0 and below --max, --hold above 0.01 s");
  }
  Sweeps sweeps;
  campaign::ForEachInParallel(
      kDofCount, settings.jobs, "sweeps",
      [](const std::string& stage, std::size_t done, std::size_t total) {
        campaign::PrintProgress("plexus_hand_fit", stage, done, total);
      },
      [&](std::size_t dof) { sweeps[dof] = RunOne(plugins, settings, dof); });
  return sweeps;
}

Sweeps ReadSweeps(const std::string& csv_file) {
  std::ifstream in(csv_file);
  if (!in) throw std::runtime_error(csv_file + ": cannot be read");
  Sweeps sweeps;
  std::string line;
  std::size_t number = 0;
  const auto fail = [&](const std::string& why) {
    throw std::runtime_error(csv_file + ":" + std::to_string(number) + ": " + why);
  };
  while (std::getline(in, line)) {
    ++number;
    if (number == 1) {
      if (line != "dof,pressure_pa,up_rad,down_rad") {
        fail("the header must be dof,pressure_pa,up_rad,down_rad");
      }
      continue;
    }
    if (line.empty()) continue;
    std::stringstream row(line);
    std::string name, p, up, down;
    std::getline(row, name, ',');
    std::getline(row, p, ',');
    std::getline(row, up, ',');
    std::getline(row, down, ',');
    const std::optional<std::size_t> dof = DofId(name);
    if (!dof) fail("\"" + name + "\" is no DOF of the layout (thumb_swivel ... little_upper)");
    try {
      std::size_t used = 0;
      const auto number_of = [&](const std::string& text) {
        const double value = std::stod(text, &used);
        if (used != text.size()) throw std::invalid_argument(text);
        return value;
      };
      sweeps[*dof].pressures_pa.push_back(number_of(p));
      sweeps[*dof].up_rad.push_back(number_of(up));
      sweeps[*dof].down_rad.push_back(number_of(down));
    } catch (const std::exception&) {
      fail("pressure_pa, up_rad and down_rad must be numbers");
    }
  }
  if (number == 0) fail("empty file");
  return sweeps;
}

std::array<hand::FeedforwardTable, kDofCount> Fit(const Sweeps& sweeps, double min_rise_rad) {
  std::array<hand::FeedforwardTable, kDofCount> tables;
  for (std::size_t dof = 0; dof < kDofCount; ++dof) {
    Result<hand::FeedforwardTable> table = hand::FitFeedforward(
        sweeps[dof].pressures_pa, sweeps[dof].up_rad, sweeps[dof].down_rad, min_rise_rad);
    if (!table.ok()) {
      throw std::runtime_error(std::string(kDofs[dof].name) + ": " + table.message());
    }
    tables[dof] = std::move(table).value();
  }
  return tables;
}

std::string ControllerInclude(const std::array<hand::FeedforwardTable, kDofCount>& tables,
                              const std::string& origin) {
  std::string text =
      "<!-- Written by plexus_hand_fit (tools/hand_fit/README.md); do not edit, regenerate.\n"
      "     From " +
      origin +
      ".\n"
      "     hand/TrackingControl with each DOF's feedforward table, the mean of its sweep up\n"
      "     and down (angles rad, pressures Pa gauge). configs/hand/tracking.xml includes it;\n"
      "     a <set> there changes the gains. -->\n"
      "<graph name=\"hand_tracking_controller\">\n"
      "  <component name=\"controller\" type=\"hand/TrackingControl\" rate=\"100\">\n";
  for (std::size_t dof = 0; dof < kDofCount; ++dof) {
    const std::string name(kDofs[dof].name);
    text += "    <param name=\"feedforward_angles_" + name + "\"\n           value=\"" +
            List(tables[dof].angles_rad) + "\"/>\n";
    text += "    <param name=\"feedforward_pressures_" + name + "\"\n           value=\"" +
            List(tables[dof].pressures_pa) + "\"/>\n";
  }
  text +=
      "    <input port=\"reference\" topic=\"hand/reference\"/>\n"
      "    <input port=\"estimate\" topic=\"hand/joint_angles\"/>\n"
      "    <input port=\"safe\" topic=\"hand/safe\"/>\n";
  for (std::size_t dof = 0; dof < kDofCount; ++dof) {
    const std::string name(kDofs[dof].name);
    text += "    <input port=\"reference_" + name + "\" topic=\"hand/reference/" + name + "\"/>\n";
  }
  text +=
      "    <output port=\"setpoints\" topic=\"hand/setpoints\"/>\n"
      "  </component>\n"
      "</graph>\n";
  return text;
}

}  // namespace plexus::hand_fit
