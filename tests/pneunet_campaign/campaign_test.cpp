#include "campaign.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "statistics.h"

namespace plexus::pneunet_campaign {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// Quantiles by hand: h = (n - 1) p, between the order statistics around h.
TEST(QuantileTest, InterpolatesBetweenOrderStatistics) {
  const std::vector<double> four = {4, 1, 3, 2};  // sorted: 1 2 3 4
  EXPECT_DOUBLE_EQ(Quantile(four, 0.5), 2.5);     // h = 1.5
  EXPECT_DOUBLE_EQ(Quantile(four, 0.25), 1.75);   // h = 0.75
  EXPECT_DOUBLE_EQ(Quantile(four, 0.75), 3.25);   // h = 2.25
  EXPECT_DOUBLE_EQ(Quantile(four, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Quantile(four, 1.0), 4.0);
  // numpy.percentile([1, 2, 3, 4, 10], [25, 50, 75]) = [2, 3, 4]: on order statistics exactly.
  const Summary five = Summarize({10, 1, 3, 2, 4});
  EXPECT_DOUBLE_EQ(five.p25, 2.0);
  EXPECT_DOUBLE_EQ(five.median, 3.0);
  EXPECT_DOUBLE_EQ(five.p75, 4.0);
  // 25 trials, as in Table III: the 7th, 13th and 19th smallest.
  std::vector<double> trials;
  for (int i = 25; i >= 1; --i) trials.push_back(i);
  const Summary table = Summarize(trials);
  EXPECT_DOUBLE_EQ(table.p25, 7.0);
  EXPECT_DOUBLE_EQ(table.median, 13.0);
  EXPECT_DOUBLE_EQ(table.p75, 19.0);
  EXPECT_DOUBLE_EQ(Quantile({7.5}, 0.25), 7.5);
}

TEST(QuantileTest, RefusesNothingAndPOutsideTheUnitInterval) {
  EXPECT_THROW(Quantile({}, 0.5), std::invalid_argument);
  EXPECT_THROW(Quantile({1, 2}, 1.5), std::invalid_argument);
  EXPECT_THROW(Quantile({1, 2}, std::nan("")), std::invalid_argument);
}

TEST(MeasuredWindowTest, WholePeriodsAtLeastThreeAndTwentySeconds) {
  const CampaignOptions options;
  EXPECT_DOUBLE_EQ(MeasuredWindow(options, 0.05), 60.0);  // 3 periods
  EXPECT_DOUBLE_EQ(MeasuredWindow(options, 0.1), 30.0);
  EXPECT_DOUBLE_EQ(MeasuredWindow(options, 0.2), 20.0);  // 4 periods
  EXPECT_DOUBLE_EQ(MeasuredWindow(options, 5), 20.0);
  EXPECT_NEAR(MeasuredWindow(options, 0.3), 20.0, 1e-12);       // 6 periods
  EXPECT_NEAR(MeasuredWindow(options, 0.33), 7 / 0.33, 1e-12);  // 6.6 periods in 20 s: 7
}

class CampaignTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    plugins_ = new internal::PluginCatalog(std::vector<std::string>{PLEXUS_BUILD_PLUGIN_DIR});
    plugins_->LoadAll();
  }
  static void TearDownTestSuite() { delete plugins_; }

  static CampaignOptions SmallCampaign(const std::string& output) {
    CampaignOptions options;
    options.config_directory = PLEXUS_SOURCE_DIR "/configs/pneunet";
    options.output_directory = (fs::current_path() / output).string();
    options.trials = 2;
    options.frequencies_hz = {0.5, 5};
    options.response_frequencies_hz = {5};
    return options;
  }

  static inline internal::PluginCatalog* plugins_ = nullptr;
};

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST_F(CampaignTest, TunesRunsEveryTrialAndWritesItsOutputs) {
  const CampaignOptions options = SmallCampaign("small");
  std::size_t reported = 0;
  const CampaignResult result = RunCampaign(
      *plugins_, options, [&](const std::string& stage, std::size_t done, std::size_t total) {
        EXPECT_LE(done, total) << stage;
        ++reported;
      });
  EXPECT_EQ(reported, 4u + 24u);

  // Full range, then the subranges' midpoints of the schedules' bounds (0, 30, 60, 90).
  ASSERT_EQ(result.tunings.size(), 4u);
  EXPECT_EQ(result.tunings[0].name, "full_range");
  EXPECT_EQ(result.tunings[1].references, "15");
  EXPECT_EQ(result.tunings[3].references, "75");
  for (const TuningRun& run : result.tunings) {
    EXPECT_GT(run.kp + run.ki, 0.0) << run.name;
    EXPECT_TRUE(fs::is_regular_file(fs::path(options.output_directory) / run.trace_file));
  }
  // Manual gains come from the graphs (Table II); automatic ones from the tunings.
  ASSERT_EQ(result.scenarios.size(), 6u);
  EXPECT_EQ(result.scenarios[0].gains.ki, std::vector<double>{2});
  EXPECT_EQ(result.scenarios[1].gains.ki, (std::vector<double>{1, 2, 5}));
  EXPECT_EQ(result.scenarios[3].gains.kp, std::vector<double>{result.tunings[0].kp});
  EXPECT_EQ(
      result.scenarios[5].gains.ki,
      (std::vector<double>{result.tunings[1].ki, result.tunings[2].ki, result.tunings[3].ki}));

  // Every controller lags at 5 Hz far more than at 0.5 Hz, and the same seed is the same rig.
  ASSERT_EQ(result.trials.size(), 6u * 2 * 2);
  for (const TrialResult& trial : result.trials) {
    EXPECT_TRUE(std::isfinite(trial.error_deg) && trial.error_deg > 0.0);
    EXPECT_EQ(trial.seed, static_cast<std::uint64_t>(trial.trial));
    if (trial.frequency_hz == 5) {
      const TrialResult& slow = result.trials[&trial - result.trials.data() - 2];
      EXPECT_EQ(slow.frequency_hz, 0.5);
      EXPECT_GT(trial.error_deg, slow.error_deg);
    }
  }
  // Two trials of one controller on different rigs differ.
  EXPECT_NE(result.trials[0].error_deg, result.trials[1].error_deg);

  WriteOutputs(result, options);
  const fs::path output = options.output_directory;
  const std::string csv = ReadFile(output / "results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 24);
  EXPECT_THAT(csv, HasSubstr("variant,tuning,frequency_hz,trial,seed,error_deg,measured_from_s,"
                             "measured_to_s,kp,ki,kd,response_directory\n"));
  EXPECT_THAT(csv, HasSubstr("\npiecewise,manual,0.5,1,1,"));
  EXPECT_THAT(csv, HasSubstr(",5,25,1 1 1,1 2 5,0 0 0,\n"));  // window [5, 25] s, Table II's gains
  // The table's cell is the median (25th, 75th percentile) of the trials: of two, the mean and
  // the quarter points between them.
  const double a = result.trials[0].error_deg, b = result.trials[1].error_deg;
  char median[32], quartiles[64];
  std::snprintf(median, sizeof median, "%.2f", (a + b) / 2);
  std::snprintf(quartiles, sizeof quartiles, " (%.2f, %.2f) |",
                std::min(a, b) + std::abs(b - a) / 4, std::max(a, b) - std::abs(b - a) / 4);
  const std::string table = ReadFile(output / "table.md");
  const std::size_t row = table.find("\n| 0.5 | ");
  ASSERT_NE(row, std::string::npos);
  const std::size_t cell = row + 9;
  const std::string first_cell = table.substr(cell, table.find('|', cell) - cell + 1);
  EXPECT_THAT(first_cell, HasSubstr(median));  // in bold when it is the row's lowest
  EXPECT_THAT(first_cell, HasSubstr(quartiles));
  EXPECT_THAT(table,
              HasSubstr("| Frequency (Hz) | Manual: Ordinary PID | Manual: Piecewise PID |"));
  EXPECT_THAT(table, HasSubstr("\n| 5 |"));
  // Responses of trial 1 at 5 Hz, for each controller.
  for (const char* name : {"ordinary_manual_5hz", "fuzzy_automatic_5hz"}) {
    EXPECT_TRUE(fs::is_regular_file(output / "responses" / name / "angle.csv")) << name;
    EXPECT_TRUE(fs::is_regular_file(output / "responses" / name / "reference.csv")) << name;
  }
  EXPECT_FALSE(fs::exists(output / "responses" / "ordinary_manual_0.5hz"));
}

// Two worker threads give the numbers of one: the hosts in one process share nothing that matters.
TEST_F(CampaignTest, ParallelTrialsAreTheSerialOnes) {
  CampaignOptions options = SmallCampaign("serial");
  options.trials = 1;
  options.frequencies_hz = {2};
  options.response_frequencies_hz = {};
  options.jobs = 1;
  const CampaignResult serial = RunCampaign(*plugins_, options, nullptr);
  options.output_directory = (fs::current_path() / "parallel").string();
  options.jobs = 2;
  const CampaignResult parallel = RunCampaign(*plugins_, options, nullptr);
  ASSERT_EQ(serial.trials.size(), parallel.trials.size());
  for (std::size_t i = 0; i < serial.trials.size(); ++i) {
    EXPECT_EQ(serial.trials[i].error_deg, parallel.trials[i].error_deg) << i;
  }
  for (std::size_t i = 0; i < serial.tunings.size(); ++i) {
    EXPECT_EQ(serial.tunings[i].kp, parallel.tunings[i].kp) << i;
  }
}

TEST_F(CampaignTest, RefusesWhatCannotRunAndNamesTheGraph) {
  CampaignOptions options = SmallCampaign("refused");
  options.trials = 0;
  EXPECT_THROW(RunCampaign(*plugins_, options, nullptr), std::invalid_argument);
  options.trials = 1;
  options.config_directory = "/nonexistent";
  try {
    RunCampaign(*plugins_, options, nullptr);
    FAIL() << "ran without graphs";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/piecewise_pid.xml"));
  }
}

}  // namespace
}  // namespace plexus::pneunet_campaign
