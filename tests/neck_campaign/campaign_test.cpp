#include "campaign.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "campaign_test_fixture.h"
#include "support/files.h"

namespace plexus::neck_campaign {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class NeckCampaignTest : public campaign::CampaignTestFixture {
 protected:
  static CampaignOptions SmallCampaign(const std::string& output) {
    CampaignOptions options;
    options.config_directory = PLEXUS_SOURCE_DIR "/configs/neck";
    options.output_directory = (fs::current_path() / output).string();
    options.payloads_g = {0, 1000};
    options.orientations_deg = {0};
    options.step_s = 12;
    return options;
  }
};

// The value of the last sample received at or before `at_s` in a std/CsvRecorder file, read
// here rather than by the test runner.
double RecordedAt(const fs::path& file, double at_s) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // receive_time_ns,header.stamp_ns,header.seq,value
  double held = std::nan("");
  while (std::getline(in, line)) {
    const double t = std::stod(line.substr(0, line.find(',')));
    if (t > at_s * 1e9) break;
    held = std::stod(line.substr(line.rfind(',') + 1));
  }
  return held;
}

const Run& Find(const CampaignResult& result, Experiment experiment, double payload) {
  for (const Run& run : result.runs) {
    if (run.experiment == experiment && run.payload_g == payload) return run;
  }
  throw std::runtime_error("no such run");
}

TEST_F(NeckCampaignTest, RunsEveryExperimentOnTwoWorkersAndWritesItsOutputs) {
  const CampaignOptions options = SmallCampaign("small");
  std::size_t reported = 0;
  const CampaignResult result =
      RunCampaign(*plugins_, options,
                  [&](const std::string&, std::size_t done, std::size_t) { reported = done; });
  // Closed loop, identification and open loop per payload, and the motor step.
  ASSERT_EQ(result.runs.size(), 7u);
  EXPECT_EQ(reported, 7u);

  // The designs as the graphs set them, on the paper's models (the loop analysis' own tests
  // check its numbers; here that the campaign reads the right components).
  ASSERT_EQ(result.designs.size(), 2u);
  EXPECT_NEAR(result.designs[0].crossover_rad_s, 12.06, 0.01);
  EXPECT_NEAR(result.designs[0].phase_margin_deg, 60.05, 0.01);
  EXPECT_NEAR(result.designs[1].crossover_rad_s, 1.0, 0.001);
  EXPECT_NEAR(result.designs[1].phase_margin_deg, 100.0, 0.01);

  // The measurements are those of the recordings, read back independently.
  const fs::path out(options.output_directory);
  const neck_campaign::Run& closed = Find(result, Experiment::kClosedLoop, 1000);
  EXPECT_DOUBLE_EQ(closed.inclination_deg,
                   RecordedAt(out / closed.recording / "neck_inclination.csv", 11.95));
  EXPECT_DOUBLE_EQ(closed.steady_state_error_deg, 15.0 - closed.inclination_deg);
  const neck_campaign::Run& ramp = Find(result, Experiment::kIdentification, 0);
  EXPECT_DOUBLE_EQ(ramp.gain, RecordedAt(out / ramp.recording / "neck_identified_gain.csv", 13.95));

  // The paper's shapes: low payloads bend less in open loop (section 6), with a lower gain on
  // the ramp (Fig. 14); the closed loop brings both near the target (section 7): within 1 deg
  // 8 s after the step (the s^-0.9 tail is slow; measured 14.28 deg at 0 g).
  EXPECT_LT(Find(result, Experiment::kOpenLoop, 0).inclination_deg,
            Find(result, Experiment::kOpenLoop, 1000).inclination_deg - 5);
  EXPECT_LT(ramp.gain, Find(result, Experiment::kIdentification, 1000).gain - 0.3);
  for (const double payload : options.payloads_g) {
    EXPECT_NEAR(Find(result, Experiment::kClosedLoop, payload).inclination_deg, 15, 1.0);
  }
  const neck_campaign::Run& motor = Find(result, Experiment::kMotorStep, 500);
  EXPECT_GT(motor.target, 60);
  EXPECT_FALSE(std::isnan(motor.settling_s));

  WriteOutputs(result, options);
  const std::string csv = testing::ReadFile(out / "results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 8);  // the header and 7 runs
  const std::string table = testing::ReadFile(out / "table.md");
  EXPECT_THAT(table, HasSubstr("## Closed loop (section 7.3)"));
  EXPECT_THAT(table, HasSubstr("| 1000 |"));
  EXPECT_TRUE(fs::exists(out / "bode.csv"));
  EXPECT_TRUE(fs::exists(out / "model_steps.csv"));
}

TEST_F(NeckCampaignTest, RefusesAPayloadOutsideThePlantsRange) {
  CampaignOptions options = SmallCampaign("refused");
  options.payloads_g = {1200};
  try {
    RunCampaign(*plugins_, options, nullptr);
    FAIL() << "a payload of 1200 g was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("1200 g is outside 0-1000 g"));
  }
}

}  // namespace
}  // namespace plexus::neck_campaign
