#include "campaign.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "testrun/assertions.h"
#include "testrun/runner.h"
#include "testrun/test_file.h"

namespace plexus::hand_campaign {

namespace {

using testrun::AssertionKind;
using testrun::AssertionSpec;
using testrun::FormatNumber;
namespace fs = std::filesystem;

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kDegPerRad = 180.0 / std::numbers::pi;
// The chips campaign_estimation.xml does not read (simulated_sensors.xml has all eleven).
constexpr const char* kUnreadChips[] = {"bno_thumb_base",   "bno_thumb_lower",  "bno_index_lower",
                                        "bno_index_upper",  "bno_middle_lower", "bno_middle_upper",
                                        "bno_little_lower", "bno_little_upper"};
// tracking.xml's lower ring phalanx (the paper's r_1): channel 8 of the layout.
constexpr const char* kRingLowerAngle = "rad[8]";
constexpr double kTrackingFrom = 1.0;  // the reference's first step (tracking.xml)
constexpr double kFinalWindow = 1.0;   // the settled error: the last 1 s (small steps: 1.5 s apart)

AssertionSpec Error(const std::string& topic, const std::string& field,
                    const std::string& reference_topic, testrun::ErrorMetric metric, double from_s,
                    double to_s, const std::string& reference_field = "value") {
  AssertionSpec spec;
  spec.kind = AssertionKind::kError;
  spec.topic = topic;
  spec.field = field;
  spec.reference_topic = reference_topic;
  spec.reference_field = reference_field;
  spec.metric = metric;
  spec.from_s = from_s;
  spec.to_s = to_s;
  spec.max_error = kInfinity;
  return spec;
}

// One lockstep run of `test`; the measured numbers in the order of test.assertions.
std::vector<double> Measure(const internal::PluginCatalog& plugins, const testrun::TestSpec& test,
                            const std::vector<std::string>& overrides,
                            const std::string& output_directory) {
  const testrun::RunSettings settings{.overrides = overrides, .output_directory = output_directory};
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

void RunEstimation(const internal::PluginCatalog& plugins, const CampaignOptions& options,
                   Estimation& run) {
  const std::string graph =
      (fs::path(options.config_directory) / "campaign_estimation.xml").string();
  testrun::TestSpec test{.name = "estimation_" + run.placement + "_" + std::to_string(run.seed),
                         .file = graph,
                         .graph_file = graph,
                         .duration_s = options.long_s,
                         .seed = static_cast<std::uint64_t>(run.seed)};
  for (const char* chip : kUnreadChips) test.removals.push_back({.component = chip});
  if (run.recording.empty()) test.removals.push_back({.component = "recorder"});
  for (const double to_s : {options.short_s, options.long_s}) {
    for (const char* estimator : kEstimators) {
      test.assertions.push_back(Error(std::string("hand/campaign_error/") + estimator, "value",
                                      "zero", testrun::ErrorMetric::kMeanAbsolute, options.from_s,
                                      to_s));
    }
  }
  for (const double to_s : {options.short_s, options.long_s}) {
    for (const char* estimator : kJointEstimators) {
      test.assertions.push_back(Error(
          std::string("hand/campaign_joint/") + estimator, "angle", "hand/campaign_joint/truth",
          testrun::ErrorMetric::kMeanAbsolute, options.from_s, to_s, "angle"));
    }
  }
  const std::string output =
      run.recording.empty() ? "" : (fs::path(options.output_directory) / run.recording).string();
  const std::vector<double> m =
      Measure(plugins, test,
              {"hand.placement=" + run.placement,
               "hand.disturbance_field=[" + FormatNumber(options.disturbance_ut) + ", 0, 0]"},
              output);
  for (std::size_t e = 0; e < kEstimators.size(); ++e) {
    run.mae_short_deg[e] = kDegPerRad * m[e];
    run.mae_long_deg[e] = kDegPerRad * m[kEstimators.size() + e];
  }
  const std::size_t joints = 2 * kEstimators.size();
  for (std::size_t e = 0; e < kJointEstimators.size(); ++e) {
    run.joint_mae_short_deg[e] = kDegPerRad * m[joints + e];
    run.joint_mae_long_deg[e] = kDegPerRad * m[joints + kJointEstimators.size() + e];
  }
}

// A tracking case as its test file defines it (its <set>s, <remove>s and <drive>s), on
// campaign_tracking.xml, measured here instead of asserted; its expect_settles kept without a
// bound.
void RunTracking(const internal::PluginCatalog& plugins, const CampaignOptions& options,
                 Tracking& run) {
  const std::string file =
      (fs::path(options.config_directory) / ("tracking_" + run.name + ".test.xml")).string();
  testrun::LoadedTest loaded = testrun::LoadTestFile(file);
  if (!loaded.errors.empty()) {
    throw std::runtime_error("cannot load " + file + campaign::DescribeErrors(loaded.errors));
  }
  testrun::TestSpec test = std::move(loaded.test);
  test.graph_file = (fs::path(options.config_directory) /
                     (run.closed_loop ? "campaign_closed_loop.xml" : "campaign_tracking.xml"))
                        .string();
  // closed_loop.xml has a reference component for every DOF (references.xml, named
  // <dof>_reference); one whose topic the case drives gives way to the drive.
  constexpr std::string_view kReferences = "hand/reference/";
  for (const testrun::DriveSpec& drive : test.drives) {
    if (!run.closed_loop || !drive.topic.starts_with(kReferences)) continue;
    const std::string writer = drive.topic.substr(kReferences.size()) + "_reference";
    if (std::none_of(
            test.removals.begin(), test.removals.end(),
            [&](const testrun::Removal& removal) { return removal.component == writer; })) {
      test.removals.push_back({.component = writer});
    }
  }
  // The true angle: hand/joint_angles is the estimate in the closed loop.
  const char* angle = run.closed_loop ? "hand/true_joint_angles" : "hand/joint_angles";
  run.duration_s = test.duration_s;
  std::vector<AssertionSpec> assertions = {
      Error(angle, kRingLowerAngle, "hand/reference/ring_lower",
            testrun::ErrorMetric::kMeanAbsolute, kTrackingFrom, test.duration_s),
      Error(angle, kRingLowerAngle, "hand/reference/ring_lower", testrun::ErrorMetric::kMax,
            test.duration_s - kFinalWindow, test.duration_s)};
  for (AssertionSpec spec : test.assertions) {
    if (spec.kind != AssertionKind::kSettles) continue;
    spec.topic = angle;
    spec.within_s = kInfinity;
    assertions.push_back(spec);
    break;
  }
  test.assertions = assertions;
  std::vector<std::string> overrides;
  if (!run.anti_windup) overrides.push_back("controller.anti_windup=none");
  const std::vector<double> m = Measure(
      plugins, test, overrides, (fs::path(options.output_directory) / run.recording).string());
  run.mean_abs_error_deg = kDegPerRad * m[0];
  run.final_max_error_deg = kDegPerRad * m[1];
  if (m.size() > 2) run.settling_s = m[2];
}

// Every DOF at once (campaign_tracking_all.xml): the graph's steps, or sines at 0.2 Hz as
// tracking_sine.test.xml's on r_1 (0.7 +- 0.26 rad; the swivels 0.3 +- 0.15 rad, within their
// 0.6 rad).
void RunAllDofs(const internal::PluginCatalog& plugins, const CampaignOptions& options,
                AllDofTracking& run) {
  const std::string graph =
      (fs::path(options.config_directory) / "campaign_tracking_all.xml").string();
  const bool sine = run.name == "sine";
  run.duration_s = sine ? 12 : 6;
  testrun::TestSpec test{.name = "tracking_all_" + run.name,
                         .file = graph,
                         .graph_file = graph,
                         .duration_s = run.duration_s};
  std::vector<std::string> overrides;
  if (!run.anti_windup) overrides.push_back("controller.anti_windup=none");
  for (std::size_t d = 0; d < hand::kDofCount; ++d) {
    const std::string dof(hand::kDofs[d].name);
    const std::string field = "rad[" + std::to_string(d) + "]";
    test.assertions.push_back(Error("hand/joint_angles", field, "hand/reference/" + dof,
                                    testrun::ErrorMetric::kMeanAbsolute, kTrackingFrom,
                                    run.duration_s));
    test.assertions.push_back(Error("hand/joint_angles", field, "hand/reference/" + dof,
                                    testrun::ErrorMetric::kMax, run.duration_s - kFinalWindow,
                                    run.duration_s));
    if (!sine) continue;
    const bool swivel = hand::kDofs[d].axis == hand::JointAxis::kZ;
    const std::string reference = dof + "_reference.";
    overrides.push_back(reference + "waveform=sine");
    overrides.push_back(reference + "frequency=0.2");
    overrides.push_back(reference + "offset=" + (swivel ? "0.3" : "0.7"));
    overrides.push_back(reference + "amplitude=" + (swivel ? "0.15" : "0.26"));
  }
  const std::vector<double> m = Measure(
      plugins, test, overrides, (fs::path(options.output_directory) / run.recording).string());
  for (std::size_t d = 0; d < hand::kDofCount; ++d) {
    run.mean_abs_error_deg[d] = kDegPerRad * m[2 * d];
    run.final_max_error_deg[d] = kDegPerRad * m[2 * d + 1];
  }
}

void Check(const CampaignOptions& options) {
  const auto refuse = [](const std::string& why) { throw std::invalid_argument(why); };
  if (options.placements.empty()) refuse("no placements");
  for (const std::string& placement : options.placements) {
    if (std::find(kPlacements.begin(), kPlacements.end(), placement) == kPlacements.end()) {
      refuse("placement \"" + placement +
             "\" is not one of palm_down, upright, on_edge (hand/SimulatedHand's placement)");
    }
  }
  if (options.repetitions < 1 || options.repetitions > 100) {
    refuse("repetitions must be from 1 to 100");
  }
  if (!(options.short_s > options.from_s + 1)) {
    refuse("the short window must end more than 1 s after the MAE's start (" +
           FormatNumber(options.from_s) + " s)");
  }
  if (!(options.long_s >= options.short_s)) refuse("the long runs must not be shorter than 70 s's");
  if (!(std::abs(options.disturbance_ut) <= 1000)) {
    refuse("the disturbance must be within +-1000 uT");
  }
  if (options.jobs < 1 || options.jobs > 64) refuse("jobs must be from 1 to 64");
}

std::string Cell(double value, const char* format = "%.3f") {
  if (std::isnan(value)) return "—";
  char text[32];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

std::size_t IndexOf(const char* estimator) {
  return static_cast<std::size_t>(
      std::find_if(kEstimators.begin(), kEstimators.end(),
                   [&](const char* name) { return std::string(name) == estimator; }) -
      kEstimators.begin());
}

}  // namespace

CampaignResult RunCampaign(const internal::PluginCatalog& plugins, const CampaignOptions& options,
                           const campaign::Progress& progress) {
  Check(options);
  const auto start = std::chrono::steady_clock::now();
  fs::create_directories(options.output_directory);
  CampaignResult result;
  for (const std::string& placement : options.placements) {
    for (int seed = 1; seed <= options.repetitions; ++seed) {
      // The first repetition of each placement is recorded for the figures.
      result.estimations.push_back({.placement = placement,
                                    .seed = seed,
                                    .recording = seed == 1 ? "runs/estimation_" + placement : ""});
      result.simulated_s += options.long_s;
    }
  }
  if (options.tracking) {
    for (const bool closed_loop : {false, true}) {
      for (const char* name : kTrackingCases) {
        for (const bool anti_windup : {true, false}) {
          result.tracking.push_back(
              {.name = name,
               .anti_windup = anti_windup,
               .closed_loop = closed_loop,
               .recording = std::string(closed_loop ? "runs/closed_loop_" : "runs/tracking_") +
                            name + (anti_windup ? "" : "_windup")});
        }
      }
    }
    for (const char* name : kAllDofCases) {
      for (const bool anti_windup : {true, false}) {
        result.all_dofs.push_back({.name = name,
                                   .anti_windup = anti_windup,
                                   .recording = std::string("runs/tracking_all_") + name +
                                                (anti_windup ? "" : "_windup")});
      }
    }
  }
  // The estimation runs are the long ones: they go first, so that the workers finish together.
  const std::size_t estimations = result.estimations.size();
  const std::size_t cases = estimations + result.tracking.size();
  const std::size_t count = cases + result.all_dofs.size();
  campaign::ForEachInParallel(count, options.jobs, "runs", progress, [&](std::size_t i) {
    if (i < estimations) {
      RunEstimation(plugins, options, result.estimations[i]);
    } else if (i < cases) {
      RunTracking(plugins, options, result.tracking[i - estimations]);
    } else {
      RunAllDofs(plugins, options, result.all_dofs[i - cases]);
    }
  });
  for (const Tracking& run : result.tracking) result.simulated_s += run.duration_s;
  for (const AllDofTracking& run : result.all_dofs) result.simulated_s += run.duration_s;
  result.wall_s = campaign::SecondsSince(start);
  return result;
}

double MeanMae(const CampaignResult& result, const std::string& placement, std::size_t estimator,
               bool long_window) {
  double sum = 0;
  int count = 0;
  for (const Estimation& run : result.estimations) {
    if (run.placement != placement) continue;
    sum += long_window ? run.mae_long_deg[estimator] : run.mae_short_deg[estimator];
    ++count;
  }
  return count == 0 ? kNotMeasured : sum / count;
}

std::string FormatTable(const CampaignResult& result, const CampaignOptions& options) {
  const std::string short_s = FormatNumber(options.short_s) + " s";
  const std::string long_s = FormatNumber(options.long_s) + " s";
  const std::size_t checked = IndexOf("ring_mekf");
  const std::size_t unchecked = IndexOf("ring_mekf_unchecked");
  const std::size_t bno = IndexOf("bno");
  // The paper's Table 1 per placement (EKF, BNO), deg.
  const auto paper_row1 = [](const std::string& placement) -> std::string {
    if (placement == "palm_down") return "3.610 / 5.102";
    if (placement == "upright") return "2.168 / 2.553";
    return "3.453 / 3.802";
  };
  std::ostringstream out;
  out << "# Hand campaign: the paper's experiments in simulation\n\n"
      << "Orientation MAE (deg) of the lower ring phalanx r_1 against the simulated truth, from "
      << FormatNumber(options.from_s) << " s, mean over " << options.repetitions
      << " seeds; MEKF on the simulated BNO055's data, BNO = its fusion quaternion; "
      << FormatNumber(options.disturbance_ut)
      << " uT of magnetic disturbance on r_1 from 20 s for 10 s.\n\n"
      << "## Test Row 1 (Table 1): the MEKF without plausibility checks, per placement\n\n"
      << "| Placement | MEKF " << short_s << " | BNO " << short_s << " | MEKF " << long_s
      << " | BNO " << long_s << " | paper (70 s) EKF / BNO |\n|---|---|---|---|---|---|\n";
  double sum_mekf = 0, sum_bno = 0;
  for (const std::string& placement : options.placements) {
    const double mekf = MeanMae(result, placement, unchecked, false);
    const double fusion = MeanMae(result, placement, bno, false);
    sum_mekf += mekf;
    sum_bno += fusion;
    out << "| " << placement << " | " << Cell(mekf) << " | " << Cell(fusion) << " | "
        << Cell(MeanMae(result, placement, unchecked, true)) << " | "
        << Cell(MeanMae(result, placement, bno, true)) << " | " << paper_row1(placement) << " |\n";
  }
  const double placements = static_cast<double>(options.placements.size());
  out << "| mean | " << Cell(sum_mekf / placements) << " | " << Cell(sum_bno / placements)
      << " | | | 3.077 / 3.819 |\n"
      << "\n## Test Row 2 (Table 2): every check, placement " << options.placements.front()
      << ", per repetition\n\n"
      << "| Seed | MEKF " << short_s << " | BNO " << short_s << " | MEKF " << long_s << " | BNO "
      << long_s << " |\n|---|---|---|---|---|\n";
  for (const Estimation& run : result.estimations) {
    if (run.placement != options.placements.front()) continue;
    out << "| " << run.seed << " | " << Cell(run.mae_short_deg[checked]) << " | "
        << Cell(run.mae_short_deg[bno]) << " | " << Cell(run.mae_long_deg[checked]) << " | "
        << Cell(run.mae_long_deg[bno]) << " |\n";
  }
  const std::string first = options.placements.front();
  out << "| mean | " << Cell(MeanMae(result, first, checked, false)) << " | "
      << Cell(MeanMae(result, first, bno, false)) << " | "
      << Cell(MeanMae(result, first, checked, true)) << " | "
      << Cell(MeanMae(result, first, bno, true)) << " |\n"
      << "\nPaper: EKF 3.151, 3.970, 3.812, 2.586 (70 s), 3.734 (500 s), mean 3.451; BNO mean "
         "3.824.\n"
      << "\n## Relative to the palm (the paper's R^{bh br1}): the lower ring joint angle's MAE "
         "(deg)\n\n| Placement | MEKF, every check "
      << short_s << " | no check " << short_s << " | BNO " << short_s << " | every check " << long_s
      << " | no check " << long_s << " | BNO " << long_s << " |\n|---|---|---|---|---|---|---|\n";
  for (const std::string& placement : options.placements) {
    out << "| " << placement << " |";
    for (const bool long_window : {false, true}) {
      for (std::size_t e = 0; e < kJointEstimators.size(); ++e) {
        double sum = 0;
        int count = 0;
        for (const Estimation& run : result.estimations) {
          if (run.placement != placement) continue;
          sum += long_window ? run.joint_mae_long_deg[e] : run.joint_mae_short_deg[e];
          ++count;
        }
        out << " " << Cell(sum / count) << " |";
      }
    }
    out << "\n";
  }
  out << "\n## What each check does (mean MAE over every placement and seed, deg)\n\n"
      << "| Filter | " << short_s << " | " << long_s << " | change against every check, " << short_s
      << " |\n|---|---|---|---|\n";
  const auto overall = [&](std::size_t estimator, bool long_window) {
    double sum = 0;
    for (const std::string& placement : options.placements) {
      sum += MeanMae(result, placement, estimator, long_window);
    }
    return sum / placements;
  };
  const char* labels[] = {"every check",
                          "no check",
                          "(1) at min_calibration 2",
                          "(2) field norm and dip off",
                          "(3) gyroscope spikes off",
                          "(4) linear acceleration off",
                          "(5) neighbour's norm off",
                          "BNO fusion"};
  for (std::size_t e = 0; e < kEstimators.size(); ++e) {
    out << "| " << labels[e] << " | " << Cell(overall(e, false)) << " | " << Cell(overall(e, true))
        << " | " << Cell(overall(e, false) - overall(checked, false), "%+.3f") << " |\n";
  }
  if (!result.tracking.empty()) {
    out << "\n## Tracking (Figs. 5-6): the lower ring phalanx's true angle against its "
           "reference\n\n"
        << "Open: the true angle as the estimate (tracking.xml); closed: the estimators in the "
           "loop (closed_loop.xml).\n\n"
        << "| Case | loop | anti-windup | mean abs error from 1 s (deg) | max error, last 1 s "
           "(deg) "
           "| settling into 3 deg (s) | paper's goal |\n|---|---|---|---|---|---|---|\n";
    for (const Tracking& run : result.tracking) {
      out << "| " << run.name << " | " << (run.closed_loop ? "closed" : "open") << " | "
          << (run.anti_windup ? "clamping" : "none") << " | " << Cell(run.mean_abs_error_deg)
          << " | " << Cell(run.final_max_error_deg) << " | " << Cell(run.settling_s, "%.2f")
          << " | below 3 deg |\n";
    }
    out << "\n## Tracking, every DOF at once: the largest error over the last 1 s (deg)\n\n"
        << "Steps of 20 deg (swivels 10 deg) at 1 s, 6 s runs; sines of 15 deg (swivels 8.6 deg) "
           "at 0.2 Hz, 12 s runs. The upper thumb phalanx on feedforward alone.\n\n| DOF |";
    for (const AllDofTracking& run : result.all_dofs) {
      out << " " << run.name << ", " << (run.anti_windup ? "clamping" : "none") << " |";
    }
    out << "\n|---|";
    for (std::size_t i = 0; i < result.all_dofs.size(); ++i) out << "---|";
    out << "\n";
    for (std::size_t d = 0; d < hand::kDofCount; ++d) {
      out << "| " << hand::kDofs[d].name << " |";
      for (const AllDofTracking& run : result.all_dofs) {
        out << " " << Cell(run.final_max_error_deg[d]) << " |";
      }
      out << "\n";
    }
  }
  return out.str();
}

void WriteOutputs(const CampaignResult& result, const CampaignOptions& options) {
  std::ostringstream csv;
  csv << "experiment,placement,seed,estimator,window_s,mae_deg,case,anti_windup,"
         "mean_abs_error_deg,final_max_error_deg,settling_s,recording\n";
  const auto number = [](double value) {
    return std::isnan(value) ? std::string() : FormatNumber(value);
  };
  for (const Estimation& run : result.estimations) {
    for (std::size_t e = 0; e < kEstimators.size(); ++e) {
      for (const auto& [window, mae] : {std::pair{options.short_s, run.mae_short_deg[e]},
                                        std::pair{options.long_s, run.mae_long_deg[e]}}) {
        csv << "estimation," << run.placement << "," << run.seed << "," << kEstimators[e] << ","
            << FormatNumber(window) << "," << number(mae) << ",,,,,," << run.recording << "\n";
      }
    }
  }
  for (const Estimation& run : result.estimations) {
    for (std::size_t e = 0; e < kJointEstimators.size(); ++e) {
      for (const auto& [window, mae] : {std::pair{options.short_s, run.joint_mae_short_deg[e]},
                                        std::pair{options.long_s, run.joint_mae_long_deg[e]}}) {
        csv << "estimation_joint," << run.placement << "," << run.seed << "," << kJointEstimators[e]
            << "," << FormatNumber(window) << "," << number(mae) << ",,,,,," << run.recording
            << "\n";
      }
    }
  }
  for (const Tracking& run : result.tracking) {
    csv << (run.closed_loop ? "closed_loop" : "tracking") << ",,,,,," << run.name << ","
        << (run.anti_windup ? "clamping" : "none") << "," << number(run.mean_abs_error_deg) << ","
        << number(run.final_max_error_deg) << "," << number(run.settling_s) << "," << run.recording
        << "\n";
  }
  for (const AllDofTracking& run : result.all_dofs) {
    for (std::size_t d = 0; d < hand::kDofCount; ++d) {
      csv << "tracking_all,,," << hand::kDofs[d].name << ",,," << run.name << ","
          << (run.anti_windup ? "clamping" : "none") << "," << number(run.mean_abs_error_deg[d])
          << "," << number(run.final_max_error_deg[d]) << ",," << run.recording << "\n";
    }
  }
  campaign::WriteFile(options.output_directory, "results.csv", csv.str());
  campaign::WriteFile(options.output_directory, "table.md", FormatTable(result, options));
}

}  // namespace plexus::hand_campaign
