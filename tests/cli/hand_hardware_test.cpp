// configs/hand/hardware.xml as a user without the hand runs it: hand_hub_sim (the eleven BNO055
// register models behind the hub, on loopback UDP) and hand_valve_sim (the valve terminal) as
// processes of their own, and the graph, unchanged but for --set of the links and the
// calibration folder, `plexus run` on the wall clock with references published over DDS
// (domain 197, no other test uses it) as its comment says to give them. It must run clean:
// no component fault, every measured DOF's angle finite and fresh, the samples' calibration at
// least criterion (1)'s min_calibration 2 (the chips run on profiles restored from the folder),
// setpoints at the terminal, the interlock never tripped. Its two bugs, a hub frame's stamps
// spanning more than the estimators' tolerance (NaN angles, the controller's fault) and a
// restored chip's CALIB_STAT of 0 (every measurement refused), each fail it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "support/files.h"
#include "support/process.h"
#include "support/udp_ports.h"

namespace plexus {
namespace {

using testing::CellsOf;
using testing::ChildProcess;
using testing::FreeUdpPorts;
using ::testing::HasSubstr;
using testing::LinesOf;
using ::testing::Not;
using testing::ProcessResult;
using testing::ReadFile;
using testing::RunProcess;
using testing::TemporaryDirectory;
using namespace std::chrono_literals;

const std::string kBin = std::string(PLEXUS_BINARY_DIR) + "/bin/";
const std::string kGraph = std::string(PLEXUS_SOURCE_DIR) + "/configs/hand/hardware.xml";
const std::string kDomain = "197";
constexpr std::size_t kSensors = 11;
constexpr std::size_t kThumbUpper = 2;  // no sensor: NaN by design

// The complete rows of a CSV the recorder may still be writing, as cells.
std::vector<std::vector<std::string>> Rows(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  if (!std::filesystem::exists(path)) return rows;
  std::string text = ReadFile(path);
  text.erase(text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1);
  const std::vector<std::string> lines = LinesOf(text);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (!lines[i].empty()) rows.push_back(CellsOf(lines[i]));
  }
  return rows;
}

// The least of the gyroscope's, accelerometer's and magnetometer's calibration in one sample of
// `topic` (plexus topic echo over DDS), or -1 without one.
int LeastCalibration(const std::string& topic) {
  const ProcessResult echo = RunProcess({kBin + "plexus", "topic", "echo", topic, "--once",
                                         "--json", "--domain", kDomain, "--timeout", "10"},
                                        {}, 30s);
  int least = -1;
  for (const char* field : {"\"gyroscope\":", "\"accelerometer\":", "\"magnetometer\":"}) {
    const std::size_t at = echo.out.find(field);
    if (at == std::string::npos) return -1;
    const int value = std::stoi(echo.out.substr(at + std::string(field).size()));
    least = least < 0 ? value : std::min(least, value);
  }
  return least;
}

// Whether one estimate's diagnostics on `topic` say its update used both the gyroscope and the
// accelerometer of its own sensor: a sample missing from its frame, or refused as uncalibrated,
// leaves them false (the estimate then runs on a borrowed rate alone).
bool UsedItsOwnSample(const std::string& topic) {
  const ProcessResult echo = RunProcess({kBin + "plexus", "topic", "echo", topic, "--once",
                                         "--json", "--domain", kDomain, "--timeout", "10"},
                                        {}, 30s);
  return echo.out.find("\"gyroscope_used\":true") != std::string::npos &&
         echo.out.find("\"accelerometer_used\":true") != std::string::npos;
}

TEST(HandHardwareTest, TheGraphRunsCleanAgainstTheSimulatedHubAndValveTerminal) {
  TemporaryDirectory output;
  const auto [hub_port, valve_port] = FreeUdpPorts();
  const auto [local_port, spare] = FreeUdpPorts();
  ASSERT_NE(local_port, hub_port);
  ASSERT_NE(local_port, valve_port);
  // Each chip's profile as an earlier run saved it (sensor_hub/README.md, "Calibration"), under
  // hand_hub_sim's UNIQUE_IDs (0xA0, zeros, the id).
  const std::string calibration = output / "calibration";
  std::filesystem::create_directories(calibration);
  for (std::size_t id = 0; id < kSensors; ++id) {
    char name[64];
    std::snprintf(name, sizeof name, "/bno055-a0%028x%02zx.calib", 0, id);
    std::ofstream(calibration + name) << std::string(44, '0') << "\n";
  }

  ChildProcess valves({kBin + "hand_valve_sim", "--port", std::to_string(valve_port),
                       "--setpoint-log", output / "valve.log"});
  ChildProcess hub({kBin + "hand_hub_sim", "udp", std::to_string(hub_port)});
  ASSERT_TRUE(hub.WaitForStdout("hand_hub_sim: udp", 30s)) << hub.err();
  ChildProcess graph(
      {kBin + "plexus", "run", kGraph, "--domain", kDomain, "--duration", "15", "--output-dir",
       output.str(), "--set", "hub.link=udp:127.0.0.1:" + std::to_string(hub_port), "--set",
       "hub.calibration_dir=" + calibration, "--set", "valves.address=127.0.0.1", "--set",
       "valves.port=" + std::to_string(valve_port), "--set",
       "valves.local_port=" + std::to_string(local_port)},
      {"PLEXUS_LOG_LEVEL=info"});
  // Every DOF given a reference, as hardware.xml's comment says: without one a channel is vented
  // and never reads its estimate.
  ChildProcess references({kBin + "plexus", "topic", "pub", "hand/reference",
                           "plexus::msg::HandJointAngles",
                           "{rad: [0.6, 0.2, 0.2, 1.5, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2]}",
                           "-r", "20", "--domain", kDomain, "--timeout", "60"});
  ASSERT_TRUE(graph.WaitForStderr("IMU_FRAMEs from the hub are fresh", 60s)) << graph.err();
  // Calibration of the samples the estimators get, on the first and last sensor of a frame.
  for (const char* topic : {"hand/imu/palm", "hand/imu/little_upper"}) {
    int least = -1;
    for (int attempt = 0; attempt < 10 && least < 2; ++attempt) least = LeastCalibration(topic);
    EXPECT_GE(least, 2) << topic << " (criterion (1)'s min_calibration)";
  }
  // The estimators take each sample in its frame, the last read (8 ms after the palm) too.
  for (const char* topic :
       {"hand/diagnostics/palm", "hand/diagnostics/ring_lower", "hand/diagnostics/little_upper"}) {
    EXPECT_TRUE(UsedItsOwnSample(topic)) << topic;
  }

  const ProcessResult ran = graph.Wait(120s);
  references.Signal(SIGINT);
  references.Wait(30s);
  ASSERT_EQ(ran.exit_code, 0) << ran.err;
  EXPECT_THAT(ran.err, Not(HasSubstr("[ERROR]")));
  EXPECT_THAT(ran.err, Not(HasSubstr("faulted")));
  EXPECT_THAT(ran.err, Not(HasSubstr("tripped")));

  // The joint angles: from 2 s on, every measured DOF finite in every row; fresh to the end (at
  // least half of 100 Hz in the last 5 s, generous for a loaded machine's skipped activations).
  const auto angles = Rows(output / "recording/hand_joint_angles.csv");
  ASSERT_GT(angles.size(), 100u) << ran.err;
  const double first = std::stod(angles.front()[1]) * 1e-9;
  const double last = std::stod(angles.back()[1]) * 1e-9;
  EXPECT_GT(last - first, 10.0);
  std::size_t recent = 0;
  for (const auto& row : angles) {
    const double t = std::stod(row[1]) * 1e-9;
    if (t > last - 5.0) ++recent;
    if (t < first + 2.0) continue;
    for (std::size_t dof = 0; dof < 12; ++dof) {
      if (dof == kThumbUpper) continue;
      ASSERT_TRUE(std::isfinite(std::stod(row[3 + dof])))
          << "DOF " << dof << " at " << t - first << " s";
    }
  }
  EXPECT_GE(recent, 250u);
  // The interlock: never tripped.
  const auto safe = Rows(output / "recording/hand_safe.csv");
  ASSERT_FALSE(safe.empty());
  for (const auto& row : safe) ASSERT_EQ(row.back(), "false");
  // The setpoints at the terminal: SETPOINTs logged, the controller's pressures among them.
  const std::vector<std::string> logged = LinesOf(ReadFile(output / "valve.log"));
  std::size_t setpoints = 0;
  bool pressurised = false;
  for (const std::string& line : logged) {
    if (line.empty() || line[0] == '#') continue;
    ++setpoints;
    const std::vector<std::string> cells = testing::SplitText(line, ' ');
    for (std::size_t i = 3; i < cells.size(); ++i) pressurised |= std::stod(cells[i]) > 1.5e5;
  }
  EXPECT_GT(setpoints, 1000u);  // 200 Hz for about 15 s
  EXPECT_TRUE(pressurised);
}

}  // namespace
}  // namespace plexus
