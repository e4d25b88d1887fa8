#include "campaign.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "campaign_test_fixture.h"
#include "statistics.h"
#include "support/files.h"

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

class CampaignTest : public campaign::CampaignTestFixture {
 protected:
  static CampaignOptions SmallCampaign(const std::string& output) {
    CampaignOptions options;
    options.config_directory = PLEXUS_SOURCE_DIR "/configs/pneunet";
    options.output_directory = (fs::current_path() / output).string();
    options.trials = 2;
    options.frequencies_hz = {0.5, 5};
    options.response_frequencies_hz = {5};
    return options;
  }
};

using CsvRow = std::map<std::string, std::string>;

// The rows of a CSV file with a header row, each by column name. The files read here (tuner
// traces, recordings of Scalar topics) hold numbers and words only: no quoting.
std::vector<CsvRow> ReadCsv(const fs::path& path) {
  std::ifstream in(path);
  std::vector<CsvRow> rows;
  std::vector<std::string> columns;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream cells_in(line);
    for (std::string cell; std::getline(cells_in, cell, ',');) cells.push_back(cell);
    if (columns.empty()) {
      columns = cells;
      continue;
    }
    CsvRow row;
    for (std::size_t i = 0; i < columns.size() && i < cells.size(); ++i) row[columns[i]] = cells[i];
    rows.push_back(std::move(row));
  }
  return rows;
}

double Number(const CsvRow& row, const std::string& column) {
  const auto cell = row.find(column);
  return cell == row.end() ? std::nan("") : std::stod(cell->second);
}

// Metric (7) computed here from a recorded response rather than by the test runner: the mean of
// |reference - angle| over the angle samples in [from, to], each against the reference sample
// received last at or before it (std/CsvRecorder's receive_time_ns is the graph time).
double MeanAbsoluteError(const fs::path& response, double from_s, double to_s) {
  const std::vector<CsvRow> angle = ReadCsv(response / "angle.csv");
  const std::vector<CsvRow> reference = ReadCsv(response / "reference.csv");
  double sum = 0.0;
  std::size_t count = 0;
  std::size_t held = 0;  // reference rows at or before the angle sample
  for (const CsvRow& sample : angle) {
    const double t = Number(sample, "receive_time_ns");
    while (held < reference.size() && Number(reference[held], "receive_time_ns") <= t) ++held;
    if (t < from_s * 1e9 || t > to_s * 1e9 || held == 0) continue;
    sum += std::abs(Number(reference[held - 1], "value") - Number(sample, "value"));
    ++count;
  }
  return count > 0 ? sum / static_cast<double>(count) : std::nan("");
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
  // What the tunings found, as README.md documents them (its gains table, to the digits it
  // prints; configs/pneunet/tuning.test.xml gives the full range's to four: seed 1 stops with
  // Kp 0.4498, Ki 1.9665, Kd 0.0009 and M 14.2986). The search and the plant are deterministic,
  // so these are exact outcomes, not tolerances of a noisy process.
  struct Documented {
    double kp, ki, kd;
  };
  const Documented documented[] = {
      {0.45, 1.97, 0.001}, {0.24, 0.61, 0.004}, {0.085, 1.82, 0.041}, {0.36, 1.74, 0.001}};
  for (std::size_t i = 0; i < result.tunings.size(); ++i) {
    const TuningRun& run = result.tunings[i];
    EXPECT_NEAR(run.kp, documented[i].kp, 0.005) << run.name;
    EXPECT_NEAR(run.ki, documented[i].ki, 0.005) << run.name;
    EXPECT_NEAR(run.kd, documented[i].kd, 0.0005) << run.name;
  }
  EXPECT_NEAR(result.tunings[0].kp, 0.4498, 0.00005);
  EXPECT_NEAR(result.tunings[0].ki, 1.9665, 0.00005);
  EXPECT_NEAR(result.tunings[0].kd, 0.0009, 0.00005);
  // Each trace, read independently of how the campaign took the gains (from the tuner's gains
  // output at the end of the run): Algorithm 1 accepts a candidate exactly when its error is at
  // most the best so far, best_error is that running best, and the gains the PID ends with are
  // those of the last accepted candidate, to the last bit (the trace prints 17 digits).
  for (const TuningRun& run : result.tunings) {
    const std::vector<CsvRow> trace = ReadCsv(fs::path(options.output_directory) / run.trace_file);
    ASSERT_GT(trace.size(), 1u) << run.name;
    double best = std::numeric_limits<double>::infinity();
    const CsvRow* best_row = nullptr;
    for (const CsvRow& row : trace) {
      const double error = Number(row, "error");
      const bool accepted = row.at("accepted") == "true";
      if (best_row != nullptr) {
        EXPECT_EQ(accepted, error <= best) << run.name << " experiment " << row.at("experiment");
      }
      if (accepted || best_row == nullptr) {
        best = error;
        best_row = &row;
      }
      EXPECT_EQ(Number(row, "best_error"), best)
          << run.name << " experiment " << row.at("experiment");
    }
    EXPECT_EQ(run.kp, Number(*best_row, "kp")) << run.name;
    EXPECT_EQ(run.ki, Number(*best_row, "ki")) << run.name;
    EXPECT_EQ(run.kd, Number(*best_row, "kd")) << run.name;
    EXPECT_LT(best, Number(trace.front(), "error")) << run.name << ": the search improved nothing";
    if (&run == &result.tunings.front()) {
      EXPECT_NEAR(best, 14.2986, 0.00005);
    }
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
  const std::string csv = testing::ReadFile(output / "results.csv");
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
  const std::string table = testing::ReadFile(output / "table.md");
  const std::size_t row = table.find("\n| 0.5 | ");
  ASSERT_NE(row, std::string::npos);
  const std::size_t cell = row + 9;
  const std::string first_cell = table.substr(cell, table.find('|', cell) - cell + 1);
  EXPECT_THAT(first_cell, HasSubstr(median));  // in bold when it is the row's lowest
  EXPECT_THAT(first_cell, HasSubstr(quartiles));
  EXPECT_THAT(table,
              HasSubstr("| Frequency (Hz) | Manual: Ordinary PID | Manual: Piecewise PID |"));
  EXPECT_THAT(table, HasSubstr("\n| 5 |"));
  // Responses of trial 1 at 5 Hz, for each controller: metric (7) recomputed from them is the
  // trial's error, over the measured window [5, 25] s (a 5 s lead-in, then 20 s).
  std::size_t recorded = 0;
  for (const TrialResult& trial : result.trials) {
    if (trial.response_directory.empty()) continue;
    ++recorded;
    EXPECT_EQ(trial.frequency_hz, 5);
    EXPECT_EQ(trial.trial, 1);
    EXPECT_NEAR(MeanAbsoluteError(output / trial.response_directory, 5.0, 25.0), trial.error_deg,
                1e-9)
        << trial.response_directory;
  }
  EXPECT_EQ(recorded, 6u);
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
