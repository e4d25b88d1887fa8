// The soft-neck campaign: the soft-neck paper's experiments (sections 4, 6, 7) in simulation,
// each a set of lockstep runs of a configs/neck graph through the test runner
// (core/src/testrun/runner.h), with --set overrides for the payload and the targets, measured by
// the runner's assertions and recorded for the figures. README.md says what is chosen and why.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "runs.h"
#include "runtime/plugin_loader.h"

namespace plexus::neck_campaign {

struct CampaignOptions {
  std::string config_directory;  // holds open_loop.xml, identification.xml, closed_loop.xml
  std::string output_directory;
  std::vector<double> payloads_g = {0, 200, 400, 500, 600, 800, 1000};
  std::vector<double> orientations_deg = {0, 45, 90};  // section 7.3's three targets
  double motor_payload_g = 500;  // the motor step's run (eq. 17's nominal payload)
  double open_loop_s = 10;       // section 6's runs
  double step_s = 40;            // section 7.3's: long enough for the s^-0.9 tail
  double settling_band = 0.02;   // of the step, around the target
  int jobs = 2;                  // worker threads
};

enum class Experiment { kMotorStep, kOpenLoop, kIdentification, kClosedLoop };
const char* ExperimentName(Experiment experiment);  // "motor_step", as in results.csv

inline constexpr double kNotMeasured = std::numeric_limits<double>::quiet_NaN();

// One lockstep run and what was measured in it (NaN: not measured in this experiment, or
// nothing to measure, as a step that never settles into the band).
struct Run {
  Experiment experiment;
  double payload_g = 0;
  double orientation_deg = 0;
  double duration_s = 0;
  std::string recording;         // relative to the output directory
  double target = kNotMeasured;  // motor step: motor 1's target (deg); closed loop: 15 deg
  double overshoot_percent = kNotMeasured;
  double settling_s = kNotMeasured;              // into target +- band of the step, from the step
  double steady_state_error_deg = kNotMeasured;  // target - measured at the end
  double inclination_deg = kNotMeasured;         // the IMU's, at the end
  double kinematic_inclination_deg = kNotMeasured;
  double orientation_measured_deg = kNotMeasured;  // the IMU's, at the end
  double kinematic_orientation_deg = kNotMeasured;
  double gain = kNotMeasured;  // identification: at the ramp's end
  double time_constant_s = kNotMeasured;
  double wall_s = 0;
};

// The frequency-domain design of a loop: a FractionalPi's gains as the graph sets them on the
// paper's plant model, with margins from the loop analysis (plugins/std/fractional_pi).
struct LoopDesign {
  std::string name;  // "motor (eq. 5 on eq. 4)"
  double kp = 0, ki = 0, lambda = 0;
  double crossover_rad_s = kNotMeasured;
  double phase_margin_deg = kNotMeasured;
};

struct CampaignResult {
  std::vector<LoopDesign> designs;  // motor, then IMU
  std::vector<Run> runs;
  double wall_s = 0;
};

// Runs every experiment on options.jobs threads; writes the recordings under runs/ and
// bode.csv, motor_step_model.csv. Throws std::runtime_error naming the run that failed.
CampaignResult RunCampaign(const internal::PluginCatalog& plugins, const CampaignOptions& options,
                           const campaign::Progress& progress);

// The tables in markdown beside the paper's statements.
std::string FormatTable(const CampaignResult& result, const CampaignOptions& options);
// Writes results.csv (one row per run) and table.md into the output directory.
void WriteOutputs(const CampaignResult& result, const CampaignOptions& options);

}  // namespace plexus::neck_campaign
