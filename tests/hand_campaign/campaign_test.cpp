#include "campaign.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "campaign_test_fixture.h"
#include "support/files.h"

namespace plexus::hand_campaign {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

class HandCampaignTest : public campaign::CampaignTestFixture {
 protected:
  // main.cpp's --quick: one placement, two seeds, 10 s and 20 s.
  static CampaignOptions SmallCampaign(const std::string& output) {
    CampaignOptions options;
    options.config_directory = PLEXUS_SOURCE_DIR "/configs/hand";
    options.output_directory = (fs::current_path() / output).string();
    options.placements = {"palm_down"};
    options.repetitions = 2;
    options.short_s = 10;
    options.long_s = 20;
    return options;
  }
};

// The mean of a std/CsvRecorder file's last column over [from_s, to_s], read here rather than
// by the test runner (the recorder keeps every tenth sample: close to, not equal to, the MAE).
double RecordedMean(const fs::path& file, double from_s, double to_s) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // receive_time_ns,header.stamp_ns,header.seq,value
  double sum = 0;
  int count = 0;
  while (std::getline(in, line)) {
    const double t = std::stod(line.substr(0, line.find(','))) * 1e-9;
    if (t < from_s || t > to_s) continue;
    sum += std::abs(std::stod(line.substr(line.rfind(',') + 1)));
    ++count;
  }
  return count == 0 ? std::nan("") : sum / count;
}

// The column `column` of a std/CsvRecorder file as (seconds, value) rows.
std::vector<std::pair<double, double>> RecordedColumn(const fs::path& file,
                                                      const std::string& column) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::size_t index = 0;
  for (std::size_t at = 0; line.substr(at, line.find(',', at) - at) != column; ++index) {
    at = line.find(',', at);
    if (at == std::string::npos) throw std::runtime_error("no column " + column);
    ++at;
  }
  std::vector<std::pair<double, double>> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> values = testing::CellsOf(line);
    rows.emplace_back(std::stod(values.at(0)) * 1e-9, std::stod(values.at(index)));
  }
  return rows;
}

std::size_t Index(const char* estimator) {
  return static_cast<std::size_t>(
      std::find_if(kEstimators.begin(), kEstimators.end(),
                   [&](const char* name) { return std::string(name) == estimator; }) -
      kEstimators.begin());
}

const Tracking& Find(const CampaignResult& result, const std::string& name, bool anti_windup,
                     bool closed_loop = false) {
  for (const Tracking& run : result.tracking) {
    if (run.name == name && run.anti_windup == anti_windup && run.closed_loop == closed_loop) {
      return run;
    }
  }
  throw std::runtime_error("no such run");
}

TEST_F(HandCampaignTest, RunsEveryExperimentOnTwoWorkersAndWritesItsOutputs) {
  const CampaignOptions options = SmallCampaign("small");
  std::size_t reported = 0;
  const CampaignResult result =
      RunCampaign(*plugins_, options,
                  [&](const std::string&, std::size_t done, std::size_t) { reported = done; });
  // Two seeds of one placement, four tracking cases open and closed loop and the two every-DOF
  // cases, each with and without anti-windup.
  ASSERT_EQ(result.estimations.size(), 2u);
  ASSERT_EQ(result.tracking.size(), 16u);
  ASSERT_EQ(result.all_dofs.size(), 4u);
  EXPECT_EQ(reported, 22u);

  // The MAE is that of the recording, read back independently (every tenth sample of it).
  const fs::path out(options.output_directory);
  const Estimation& first = result.estimations[0];
  ASSERT_FALSE(first.recording.empty());
  EXPECT_TRUE(result.estimations[1].recording.empty());
  const std::size_t checked = Index("ring_mekf");
  const std::size_t bno = Index("bno");
  EXPECT_NEAR(first.mae_long_deg[checked],
              kDegPerRad * RecordedMean(out / first.recording / "hand_campaign_error_ring_mekf.csv",
                                        options.from_s, options.long_s),
              0.05);
  EXPECT_NEAR(first.mae_long_deg[bno],
              kDegPerRad * RecordedMean(out / first.recording / "hand_campaign_error_bno.csv",
                                        options.from_s, options.long_s),
              0.05);
  // Seeds differ; every estimator measured.
  EXPECT_NE(first.mae_long_deg[bno], result.estimations[1].mae_long_deg[bno]);
  for (const Estimation& run : result.estimations) {
    for (std::size_t e = 0; e < kEstimators.size(); ++e) {
      EXPECT_FALSE(std::isnan(run.mae_short_deg[e])) << kEstimators[e];
    }
  }
  // The disturbance (from 20 s) is outside the quick runs: with undisturbed fields the checks
  // change nothing much, and the MEKF beats the chip's fusion (measured 0.2 against 0.35 deg);
  // criterion (1) at its default refuses every measurement of a restored chip (16 deg).
  EXPECT_LT(MeanMae(result, "palm_down", checked, true), 1.0);
  EXPECT_LT(MeanMae(result, "palm_down", checked, true), MeanMae(result, "palm_down", bno, true));
  EXPECT_GT(MeanMae(result, "palm_down", Index("ring_mekf_calib2"), true), 5.0);

  // r_1 relative to the palm: the truth's joint angle is the simulated hand's (the mounting and
  // axis of campaign_estimation.xml are right), and the estimates' errors are measured and small
  // (measured 0.1-0.3 deg), the MEKF's below the fusion's.
  const auto true_angle =
      RecordedColumn(out / first.recording / "hand_true_joint_angles.csv", "rad[8]");
  const auto joint_truth =
      RecordedColumn(out / first.recording / "hand_campaign_joint_truth.csv", "angle");
  std::size_t compared = 0;
  for (std::size_t i = 0, j = 0; i < joint_truth.size(); ++i) {
    while (j + 1 < true_angle.size() && true_angle[j].first < joint_truth[i].first) ++j;
    if (true_angle[j].first != joint_truth[i].first) continue;
    EXPECT_NEAR(joint_truth[i].second, true_angle[j].second, 1e-9) << joint_truth[i].first;
    ++compared;
  }
  EXPECT_GT(compared, 100u);
  for (const Estimation& run : result.estimations) {
    for (std::size_t e = 0; e < kJointEstimators.size(); ++e) {
      EXPECT_GT(run.joint_mae_long_deg[e], 0.0) << kJointEstimators[e];
      EXPECT_LT(run.joint_mae_long_deg[e], 1.0) << kJointEstimators[e];
    }
    EXPECT_LT(run.joint_mae_long_deg[0], run.joint_mae_long_deg[2]);
  }

  // Tracking: the paper's goal on the step and the sine; the blocked finger settles only with
  // anti-windup (tracking_blocked*.test.xml).
  EXPECT_LT(Find(result, "step", true).final_max_error_deg, 3.0);
  EXPECT_LT(Find(result, "small_steps", true).final_max_error_deg, 3.0);
  EXPECT_LT(Find(result, "sine", true).final_max_error_deg, 3.0);
  EXPECT_LT(Find(result, "blocked", true).settling_s, 3.5);
  EXPECT_TRUE(std::isnan(Find(result, "blocked", false).settling_s));
  EXPECT_GT(Find(result, "blocked", false).final_max_error_deg, 3.0);
  // The same with the estimators in the loop (closed_loop.xml): the true angle within 3 deg,
  // its error above the open loop's by the estimate's (measured 0.74 against 0.008 deg after
  // the step), the blocked finger back only with anti-windup.
  for (const char* name : {"small_steps", "step", "sine"}) {
    EXPECT_LT(Find(result, name, true, true).final_max_error_deg, 3.0) << name;
  }
  EXPECT_GT(Find(result, "step", true, true).final_max_error_deg,
            Find(result, "step", true).final_max_error_deg);
  EXPECT_LT(Find(result, "blocked", true, true).settling_s, 4.0);
  EXPECT_TRUE(std::isnan(Find(result, "blocked", false, true).settling_s));
  EXPECT_TRUE(
      fs::exists(out / Find(result, "step", true, true).recording / "hand_true_joint_angles.csv"));

  // Every DOF with feedback ends its step within the paper's 3 deg (measured 0.2 deg at most);
  // the upper thumb phalanx, on feedforward alone, keeps what its fitted curve misses.
  for (const AllDofTracking& run : result.all_dofs) {
    for (std::size_t d = 0; d < hand::kDofCount; ++d) {
      if (hand::kDofs[d].name == "thumb_upper") continue;
      EXPECT_LT(run.final_max_error_deg[d], 3.0) << run.name << " " << hand::kDofs[d].name;
    }
    EXPECT_GT(run.final_max_error_deg[2], run.final_max_error_deg[8]) << run.name;
  }
  // r_1 in the every-DOF step: the error of the recording, read back.
  const AllDofTracking& step = result.all_dofs[0];
  ASSERT_EQ(step.name, "step");
  const auto angle = RecordedColumn(out / step.recording / "hand_joint_angles.csv", "rad[8]");
  const auto reference =
      RecordedColumn(out / step.recording / "hand_reference_ring_lower.csv", "value");
  // Its mean absolute error from 1 s (the step's transient in it: measured 0.51 deg), from every
  // tenth sample of the angle.
  double sum = 0;
  int count = 0;
  std::size_t held = 0;
  for (const auto& [t, value] : angle) {
    while (held + 1 < reference.size() && reference[held + 1].first <= t) ++held;
    if (t < 1.0) continue;
    sum += std::abs(value - reference[held].second);
    ++count;
  }
  ASSERT_GT(count, 0);
  EXPECT_GT(step.mean_abs_error_deg[8], 0.2);
  EXPECT_NEAR(step.mean_abs_error_deg[8], kDegPerRad * sum / count, 0.05);

  WriteOutputs(result, options);
  const std::string csv = testing::ReadFile(out / "results.csv");
  const std::string table = testing::ReadFile(out / "table.md");
  // The header, 2 runs x 8 estimators x 2 windows, 2 x 3 joint angles x 2 windows, 16 tracking
  // runs, 4 runs x 12 DOF.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 32 + 12 + 16 + 48);
  EXPECT_THAT(table, HasSubstr("| thumb_upper |"));
  EXPECT_THAT(table, HasSubstr("## Test Row 1 (Table 1)"));
  EXPECT_THAT(table, HasSubstr("| blocked | closed | none |"));
  EXPECT_TRUE(fs::exists(out / "runs/tracking_blocked_windup/hand_joint_angles.csv"));
}

TEST_F(HandCampaignTest, RefusesAnUnknownPlacement) {
  CampaignOptions options = SmallCampaign("refused");
  options.placements = {"sideways"};
  try {
    RunCampaign(*plugins_, options, nullptr);
    FAIL() << "placement sideways was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("not one of palm_down, upright, on_edge"));
  }
}

}  // namespace
}  // namespace plexus::hand_campaign
