#include "campaign.h"

#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "std/fractional_pi/loop_analysis.h"
#include "testrun/assertions.h"
#include "testrun/runner.h"

namespace plexus::neck_campaign {

namespace {

using campaign::GraphParameter;
using testrun::AssertionKind;
using testrun::AssertionSpec;
using testrun::FormatNumber;
namespace fs = std::filesystem;

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// The motor model of eq. 4: the drive's velocity loop a / (s + a), a = 54.89 rad/s, and the
// encoder's k_enc = 6 deg/s per rpm into the position (motor_loops.xml, std/FractionalPi's
// README); eq. 17: the neck from inclination command to measured inclination at 500 g.
constexpr double kMotorPole = 54.89;
constexpr double kEncoderGain = 6.0;
constexpr double kNeckGain = 0.65;
constexpr double kNeckTimeConstant = 0.156;
// Samples are read this long before the end of a run: the newest sample at or before it.
constexpr double kBeforeEnd = 0.05;

std::string GraphPath(const CampaignOptions& options, const char* file) {
  return (fs::path(options.config_directory) / file).string();
}

double GraphNumber(const std::string& graph, const std::string& component, const char* name) {
  const std::string text = GraphParameter(graph, component, name);
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0') {
    throw std::runtime_error(graph + ": " + component + "." + name + " \"" + text +
                             "\" is not a number");
  }
  return value;
}

AssertionSpec ValueAt(const char* topic, double at_s) {
  AssertionSpec spec;
  spec.kind = AssertionKind::kValue;
  spec.topic = topic;
  spec.field = "value";
  spec.at_s = at_s;
  spec.tolerance = kInfinity;
  return spec;
}

// Overshoot beyond `target` and settling into target +- band, of `topic` from `from_s`.
std::vector<AssertionSpec> StepMeasures(const char* topic, double from_s, double target,
                                        double band) {
  AssertionSpec overshoot;
  overshoot.kind = AssertionKind::kOvershoot;
  overshoot.topic = topic;
  overshoot.field = "value";
  overshoot.from_s = from_s;
  overshoot.final_value = target;
  overshoot.max_percent = kInfinity;
  AssertionSpec settles;
  settles.kind = AssertionKind::kSettles;
  settles.topic = topic;
  settles.field = "value";
  settles.from_s = from_s;
  settles.target = target;
  settles.band = band;
  settles.within_s = kInfinity;
  return {overshoot, settles};
}

const char* GraphOf(Experiment experiment) {
  switch (experiment) {
    case Experiment::kMotorStep:
    case Experiment::kOpenLoop:
      return "open_loop.xml";
    case Experiment::kIdentification:
      return "identification.xml";
    case Experiment::kClosedLoop:
      return "closed_loop.xml";
  }
  return "";
}

std::string RunName(const Run& run) {
  std::string name =
      std::string(ExperimentName(run.experiment)) + "_" + FormatNumber(run.payload_g) + "g";
  if (run.experiment == Experiment::kClosedLoop) {
    name += "_" + FormatNumber(run.orientation_deg) + "deg";
  }
  return name;
}

// One lockstep run of `test` with the run's payload and orientation; the measured numbers in
// the order of test.assertions.
std::vector<double> Measure(const internal::PluginCatalog& plugins, const Run& run,
                            testrun::TestSpec test, const std::string& output_directory) {
  testrun::RunSettings settings{
      .overrides = {"plant.payload=" + FormatNumber(run.payload_g),
                    "orientation_target.amplitude=" + FormatNumber(run.orientation_deg)},
      .output_directory = output_directory};
  // The virtual CAN bus is a name in the process: each run's hosts get their own, so that
  // runs on other workers are not on it (motor_loops.xml: the including graph sets the bus).
  const std::string bus = "virtual:" + RunName(run);
  for (const char* component : {"master", "drive1", "drive2", "drive3", "sim1", "sim2", "sim3"}) {
    settings.overrides.push_back(std::string(component) + ".bus=" + bus);
  }
  if (output_directory.empty()) test.removals.push_back({.component = "recorder"});
  const testrun::TestOutcome outcome = testrun::RunTest(test, plugins, settings);
  if (!outcome.errors.empty()) {
    throw std::runtime_error(test.name + " failed:" + campaign::DescribeErrors(outcome.errors));
  }
  std::vector<double> measured;
  for (const testrun::AssertionResult& result : outcome.results) {
    measured.push_back(result.measured);
  }
  return measured;
}

void RunOne(const internal::PluginCatalog& plugins, const CampaignOptions& options, Run& run) {
  const auto start = std::chrono::steady_clock::now();
  const std::string graph = GraphPath(options, GraphOf(run.experiment));
  run.recording = "runs/" + RunName(run);
  const std::string recording = (fs::path(options.output_directory) / run.recording).string();
  testrun::TestSpec test{.name = RunName(run), .file = graph, .graph_file = graph};
  const double step_at = GraphNumber(graph, "inclination_target", "start_time");
  const double end = run.duration_s - kBeforeEnd;
  switch (run.experiment) {
    case Experiment::kMotorStep: {
      // Motor 1's target once the step is commanded (the inverse kinematics of 15 deg), then
      // its step response against it.
      test.duration_s = step_at + 0.1;
      test.assertions = {ValueAt("motor1/target_deg", step_at + kBeforeEnd)};
      run.target = Measure(plugins, run, test, "").at(0);
      test.duration_s = run.duration_s;
      test.assertions = StepMeasures("motor1/position_deg", step_at, run.target,
                                     options.settling_band * run.target);
      const std::vector<double> m = Measure(plugins, run, test, recording);
      run.overshoot_percent = m[0];
      run.settling_s = m[1];
      break;
    }
    case Experiment::kOpenLoop:
    case Experiment::kClosedLoop: {
      test.duration_s = run.duration_s;
      test.assertions = {
          ValueAt("neck/inclination", end), ValueAt("neck/kinematic_inclination", end),
          ValueAt("neck/orientation", end), ValueAt("neck/kinematic_orientation", end)};
      if (run.experiment == Experiment::kClosedLoop) {
        run.target = GraphNumber(graph, "inclination_target", "amplitude");
        for (AssertionSpec& spec : StepMeasures("neck/inclination", step_at, run.target,
                                                options.settling_band * run.target)) {
          test.assertions.push_back(spec);
        }
      }
      const std::vector<double> m = Measure(plugins, run, test, recording);
      run.inclination_deg = m[0];
      run.kinematic_inclination_deg = m[1];
      // Orientations in (-180, 180]: the kinematics writes -0.001 deg as 359.999.
      run.orientation_measured_deg = std::remainder(m[2], 360.0);
      run.kinematic_orientation_deg = std::remainder(m[3], 360.0);
      if (run.experiment == Experiment::kClosedLoop) {
        run.overshoot_percent = m[4];
        run.settling_s = m[5];
        run.steady_state_error_deg = run.target - run.inclination_deg;
      }
      break;
    }
    case Experiment::kIdentification: {
      test.duration_s = run.duration_s;
      test.assertions = {ValueAt("neck/identified_gain", end),
                         ValueAt("neck/identified_time_constant", end)};
      const std::vector<double> m = Measure(plugins, run, test, recording);
      run.gain = m[0];
      run.time_constant_s = m[1];
      break;
    }
  }
  run.wall_s = campaign::SecondsSince(start);
}

LoopDesign Design(const std::string& name, const std::string& graph, const std::string& component,
                  const std_blocks::Plant& plant) {
  LoopDesign design{.name = name,
                    .kp = GraphNumber(graph, component, "kp"),
                    .ki = GraphNumber(graph, component, "ki"),
                    .lambda = GraphNumber(graph, component, "lambda")};
  if (const auto margins = std_blocks::AnalyseLoop({design.kp, design.ki, design.lambda}, plant)) {
    design.crossover_rad_s = margins->crossover;
    design.phase_margin_deg = margins->phase_margin_deg;
  }
  return design;
}

// bode.csv (the open loops of the two designs) and model_steps.csv (their exact closed-loop
// unit step responses): what the designs promise, beside what the simulation does.
void WriteModels(const std::vector<LoopDesign>& designs,
                 const std::vector<std_blocks::Plant>& plants, const CampaignOptions& options) {
  std::ostringstream bode;
  bode << "w_rad_s";
  for (const char* loop : {"motor", "imu"}) bode << "," << loop << "_db," << loop << "_deg";
  bode << "\n";
  for (int i = 0; i <= 250; ++i) {
    const double w = std::pow(10.0, -2.0 + i / 50.0);  // 0.01 to 1000 rad/s
    bode << FormatNumber(w);
    for (std::size_t d = 0; d < designs.size(); ++d) {
      const std_blocks::FractionalPiGains gains{designs[d].kp, designs[d].ki, designs[d].lambda};
      const std::complex<double> jw(0.0, w);
      const double magnitude =
          std::abs(std_blocks::FractionalPiResponse(gains, jw) * plants[d].Response(jw));
      bode << "," << FormatNumber(20.0 * std::log10(magnitude)) << ","
           << FormatNumber(std_blocks::OpenLoopPhaseDeg(gains, plants[d], w));
    }
    bode << "\n";
  }
  campaign::WriteFile(options.output_directory, "bode.csv", bode.str());
  std::ostringstream steps;
  steps << "t_s,motor,imu\n";
  for (int i = 1; i <= 800; ++i) {
    const double t = i * options.step_s / 800.0;
    steps << FormatNumber(t);
    for (std::size_t d = 0; d < designs.size(); ++d) {
      const std_blocks::FractionalPiGains gains{designs[d].kp, designs[d].ki, designs[d].lambda};
      steps << "," << FormatNumber(std_blocks::ClosedLoopStepResponse(gains, plants[d], t));
    }
    steps << "\n";
  }
  campaign::WriteFile(options.output_directory, "model_steps.csv", steps.str());
}

void Check(const CampaignOptions& options) {
  const auto refuse = [](const std::string& why) { throw std::invalid_argument(why); };
  if (options.payloads_g.empty()) refuse("no payloads");
  for (const double payload : options.payloads_g) {
    if (!(payload >= 0 && payload <= 1000)) {
      refuse("payload " + FormatNumber(payload) + " g is outside 0-1000 g (plant.payload)");
    }
  }
  if (options.orientations_deg.empty()) refuse("no orientations");
  if (!(options.step_s > 5)) refuse("the closed-loop step runs must last more than 5 s");
  if (!(options.open_loop_s > 5)) refuse("the open-loop runs must last more than 5 s");
  if (!(options.settling_band > 0 && options.settling_band < 1)) {
    refuse("the settling band must lie strictly between 0 and 1 (a fraction of the step)");
  }
  if (options.jobs < 1 || options.jobs > 64) refuse("jobs must be from 1 to 64");
}

std::string Cell(double value, const char* format = "%.2f") {
  if (std::isnan(value)) return "—";
  char text[32];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

}  // namespace

const char* ExperimentName(Experiment experiment) {
  switch (experiment) {
    case Experiment::kMotorStep:
      return "motor_step";
    case Experiment::kOpenLoop:
      return "open_loop";
    case Experiment::kIdentification:
      return "identification";
    case Experiment::kClosedLoop:
      return "closed_loop";
  }
  return "";
}

CampaignResult RunCampaign(const internal::PluginCatalog& plugins, const CampaignOptions& options,
                           const campaign::Progress& progress) {
  Check(options);
  const auto start = std::chrono::steady_clock::now();
  fs::create_directories(options.output_directory);
  CampaignResult result;
  const std::vector<std_blocks::Plant> plants = {
      std_blocks::Plant::Motor(kMotorPole, kEncoderGain),
      std_blocks::Plant::FirstOrder(kNeckGain, kNeckTimeConstant)};
  result.designs = {Design("motor (eq. 5 on eq. 4)", GraphPath(options, "motor_loops.xml"),
                           "motor_loop1", plants[0]),
                    Design("IMU (eq. 18 on eq. 17)", GraphPath(options, "closed_loop.xml"),
                           "inclination_loop", plants[1])};
  WriteModels(result.designs, plants, options);

  const std::string identification = GraphPath(options, "identification.xml");
  const double ramp_end_s = GraphNumber(identification, "inclination_target", "start_time") +
                            GraphNumber(identification, "inclination_target", "ramp_duration");
  // The longest runs first, so that the two workers finish together.
  for (const double orientation : options.orientations_deg) {
    for (const double payload : options.payloads_g) {
      result.runs.push_back({.experiment = Experiment::kClosedLoop,
                             .payload_g = payload,
                             .orientation_deg = orientation,
                             .duration_s = options.step_s});
    }
  }
  for (const double payload : options.payloads_g) {
    result.runs.push_back({.experiment = Experiment::kIdentification,
                           .payload_g = payload,
                           .duration_s = ramp_end_s});
    result.runs.push_back({.experiment = Experiment::kOpenLoop,
                           .payload_g = payload,
                           .duration_s = options.open_loop_s});
  }
  result.runs.push_back({.experiment = Experiment::kMotorStep,
                         .payload_g = options.motor_payload_g,
                         .duration_s = options.open_loop_s});
  campaign::ForEachInParallel(result.runs.size(), options.jobs, "runs", progress,
                              [&](std::size_t i) { RunOne(plugins, options, result.runs[i]); });
  result.wall_s = campaign::SecondsSince(start);
  return result;
}

std::string FormatTable(const CampaignResult& result, const CampaignOptions& options) {
  const auto runs_of = [&](Experiment experiment) {
    std::vector<const Run*> runs;
    for (const Run& run : result.runs) {
      if (run.experiment == experiment) runs.push_back(&run);
    }
    return runs;
  };
  const std::string band = FormatNumber(100 * options.settling_band) + " %";
  std::ostringstream out;
  out << "# Soft-neck campaign: the paper's experiments in simulation\n\n"
      << "## Motor loops (section 4, Figs. 5-7)\n\n"
      << "| Loop | kp | ki | lambda | crossover (rad/s) | phase margin (deg) | paper |\n"
      << "|---|---|---|---|---|---|---|\n";
  const char* specs[] = {"12 rad/s, 60 deg", "1 rad/s, 100 deg"};
  for (std::size_t d = 0; d < result.designs.size(); ++d) {
    const LoopDesign& design = result.designs[d];
    out << "| " << design.name << " | " << FormatNumber(design.kp) << " | "
        << FormatNumber(design.ki) << " | " << FormatNumber(design.lambda) << " | "
        << Cell(design.crossover_rad_s) << " | " << Cell(design.phase_margin_deg) << " | "
        << specs[d] << " |\n";
  }
  for (const Run* run : runs_of(Experiment::kMotorStep)) {
    out << "\nMotor 1's step to " << Cell(run->target) << " deg (15 deg of inclination at "
        << "orientation 0, " << FormatNumber(run->payload_g) << " g) on the simulated drives: "
        << "overshoot " << Cell(run->overshoot_percent, "%.1f") << " %, settling into " << band
        << " " << Cell(run->settling_s) << " s.\n";
  }
  out << "\n## Open loop (section 6, Figs. 11-12): 15 deg at orientation 0, at "
      << FormatNumber(options.open_loop_s) << " s\n\n"
      << "| Payload (g) | IMU inclination (deg) | kinematic inclination (deg) | IMU / kinematic "
         "| IMU orientation (deg) | kinematic orientation (deg) |\n|---|---|---|---|---|---|\n";
  for (const Run* run : runs_of(Experiment::kOpenLoop)) {
    out << "| " << FormatNumber(run->payload_g) << " | " << Cell(run->inclination_deg) << " | "
        << Cell(run->kinematic_inclination_deg) << " | "
        << Cell(run->inclination_deg / run->kinematic_inclination_deg) << " | "
        << Cell(run->orientation_measured_deg) << " | " << Cell(run->kinematic_orientation_deg)
        << " |\n";
  }
  out << "\nPaper: the encoders follow the kinematics; the IMU shows the tip short of the target "
         "at low payloads and past it at high ones.\n"
      << "\n## Identification (Fig. 14): RLS at the end of the 0-10 deg ramp\n\n"
      << "| Payload (g) | kn | tau (s) |\n|---|---|---|\n";
  for (const Run* run : runs_of(Experiment::kIdentification)) {
    out << "| " << FormatNumber(run->payload_g) << " | " << Cell(run->gain, "%.3f") << " | "
        << Cell(run->time_constant_s, "%.3f") << " |\n";
  }
  out << "\nPaper: eq. 17 at 500 g, kn 0.65 and tau 0.156 s (mean values); gains approach one, "
         "time constants grow with inclination.\n"
      << "\n## Closed loop (section 7.3): 15 deg inclination steps, "
      << FormatNumber(options.step_s) << " s runs\n\n"
      << "Overshoot in % of the step, settling time into " << band
      << " of the step around the target (s after the step; — : not settled by the end), "
      << "steady-state error target - IMU inclination at the end (deg).\n\n| Payload (g) |";
  for (const double orientation : options.orientations_deg) {
    out << " " << FormatNumber(orientation) << " deg: overshoot | settling | error |";
  }
  out << " kinematic inclination at 0 deg (Fig. 21) | paper |\n|---|";
  for (std::size_t i = 0; i < options.orientations_deg.size(); ++i) out << "---|---|---|";
  out << "---|---|\n";
  const std::vector<const Run*> closed = runs_of(Experiment::kClosedLoop);
  for (const double payload : options.payloads_g) {
    out << "| " << FormatNumber(payload) << " |";
    double kinematic = kNotMeasured;
    for (const double orientation : options.orientations_deg) {
      for (const Run* run : closed) {
        if (run->payload_g != payload || run->orientation_deg != orientation) continue;
        out << " " << Cell(run->overshoot_percent, "%.1f") << " | " << Cell(run->settling_s)
            << " | " << Cell(run->steady_state_error_deg, "%.3f") << " |";
        if (orientation == options.orientations_deg.front()) {
          kinematic = run->kinematic_inclination_deg;
        }
      }
    }
    const char* paper = payload >= 400 && payload <= 600 ? "6.6-10 %, 1.4-2.2 s, zero error"
                        : payload >= 1000                ? "close to instability"
                                                         : "zero error";
    out << " " << Cell(kinematic) << " | " << paper << " |\n";
  }
  return out.str();
}

void WriteOutputs(const CampaignResult& result, const CampaignOptions& options) {
  std::ostringstream results;
  results << "experiment,payload_g,orientation_deg,duration_s,target_deg,overshoot_percent,"
             "settling_s,steady_state_error_deg,inclination_deg,kinematic_inclination_deg,"
             "orientation_deg_measured,kinematic_orientation_deg,gain,time_constant_s,"
             "recording\n";
  const auto number = [](double value) {
    return std::isnan(value) ? std::string() : FormatNumber(value);
  };
  for (const Run& run : result.runs) {
    results << ExperimentName(run.experiment) << "," << FormatNumber(run.payload_g) << ","
            << FormatNumber(run.orientation_deg) << "," << FormatNumber(run.duration_s) << ","
            << number(run.target) << "," << number(run.overshoot_percent) << ","
            << number(run.settling_s) << "," << number(run.steady_state_error_deg) << ","
            << number(run.inclination_deg) << "," << number(run.kinematic_inclination_deg) << ","
            << number(run.orientation_measured_deg) << "," << number(run.kinematic_orientation_deg)
            << "," << number(run.gain) << "," << number(run.time_constant_s) << "," << run.recording
            << "\n";
  }
  campaign::WriteFile(options.output_directory, "results.csv", results.str());
  campaign::WriteFile(options.output_directory, "table.md", FormatTable(result, options));
}

}  // namespace plexus::neck_campaign
