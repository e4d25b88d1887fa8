// The soft neck's closed loop across two processes, as configs/neck/README.md describes it:
// configs/neck/plant_udp.xml (the simulated drives behind a cannelloni UDP tunnel, the simulated
// neck, its IMU's inclination published over DDS) and configs/neck/closed_loop_udp.xml (the
// motor loops on the other end of the tunnel, the IMU loop on the inclination that comes over
// DDS, the interlock), both `plexus run` on the wall clock, on two free UDP ports and DDS domain
// 213 (no other test uses it). The loop must bring the inclination to the 15 deg target; then
// the plant is killed, and the controller must trip its interlock and hold its IMU loop.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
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
using testing::ProcessResult;
using testing::ReadFile;
using testing::TemporaryDirectory;
using namespace std::chrono_literals;

const std::string kPlexus = std::string(PLEXUS_BINARY_DIR) + "/bin/plexus";
const std::string kConfigs = std::string(PLEXUS_SOURCE_DIR) + "/configs/neck/";
const std::string kDomain = "213";

std::string Tunnel(int remote_port, int local_port) {
  return "cannelloni:udp://127.0.0.1:" + std::to_string(remote_port) +
         "?local=" + std::to_string(local_port);
}

// The values recorded on one topic (a Flag's false and true as 0 and 1), of complete rows only:
// the recorder may be writing.
std::vector<double> Recorded(const TemporaryDirectory& directory, const std::string& file) {
  std::vector<double> values;
  if (!std::filesystem::exists(directory / file)) return values;
  std::string text = ReadFile(directory / file);
  text.erase(text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1);
  const std::vector<std::string> lines = LinesOf(text);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    const std::string cell = CellsOf(lines[i]).back();
    values.push_back(cell == "true" ? 1 : cell == "false" ? 0 : std::stod(cell));
  }
  return values;
}

// Polls the recording (flushed every 100 ms) until `done` holds of it, at most `timeout`.
template <typename Predicate>
bool WaitForRecording(const TemporaryDirectory& directory, const std::string& file,
                      std::chrono::seconds timeout, Predicate done) {
  const auto give_up = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < give_up) {
    if (done(Recorded(directory, file))) return true;
    std::this_thread::sleep_for(50ms);
  }
  return done(Recorded(directory, file));
}

TEST(NeckUdpTest, TheLoopClosesAcrossTwoProcessesAndAKilledPlantTripsTheInterlock) {
  TemporaryDirectory plant_output;
  TemporaryDirectory output;
  const auto [controller_port, plant_port] = FreeUdpPorts();

  // The plant first: the controller's drives wait 2 s for its boot-ups. No supervisor, so that
  // the process SIGKILL reaches is the host itself. Info lines, for the calibration's.
  std::vector<std::string> plant_command = {
      kPlexus,           "run",          kConfigs + "plant_udp.xml", "--domain", kDomain,
      "--no-supervisor", "--output-dir", plant_output.str()};
  for (const char* sim : {"sim1", "sim2", "sim3"}) {
    plant_command.push_back("--set");
    plant_command.push_back(std::string(sim) + ".bus=" + Tunnel(controller_port, plant_port));
  }
  ChildProcess plant(plant_command, {"PLEXUS_LOG_LEVEL=info"});
  // Stepping, and its IMU calibrated (500 estimates, 2.5 s, the neck straight): the controller's
  // target then finds the offsets known.
  ASSERT_TRUE(plant.WaitForStderr("[INFO] [tilt] calibrated", 60s)) << plant.err();

  std::vector<std::string> controller_command = {
      kPlexus,      "run",   kConfigs + "closed_loop_udp.xml",
      "--domain",   kDomain, "--output-dir",
      output.str(), "--set", "master.bus=" + Tunnel(plant_port, controller_port)};
  for (const char* drive : {"drive1", "drive2", "drive3"}) {
    controller_command.push_back("--set");
    controller_command.push_back(std::string(drive) +
                                 ".bus=cannelloni:udp://127.0.0.1:" + std::to_string(plant_port));
  }
  ChildProcess controller(controller_command, {"PLEXUS_LOG_LEVEL=info"});

  // The target is 15 deg from 4 s. In lockstep (closed_loop.test.xml) the measured inclination
  // is 14.39 deg at 10 s and 15.00 from 25 s, without overshoot; open loop it would stay near
  // 9.7 deg (eq. 17's kn 0.65), and with a dead tunnel or no inclination over DDS at 0. Here:
  // ten consecutive recorded samples (about 0.1 s) within 0.5 deg of 15, within 60 s of wall clock
  // (lockstep reaches the band after about 11 s; a loaded machine delays the processes' start
  // and their steps, which the integral absorbs).
  const auto near_target = [](const std::vector<double>& inclination) {
    if (inclination.size() < 10) return false;
    return std::all_of(inclination.end() - 10, inclination.end(),
                       [](double value) { return std::abs(value - 15) <= 0.5; });
  };
  ASSERT_TRUE(WaitForRecording(output, "neck_inclination.csv", 60s, near_target))
      << controller.err() << plant.err();
  const std::vector<double> inclination = Recorded(output, "neck_inclination.csv");
  // Within 5 % of the step (lockstep: none; the wall clock's late steps add a little).
  EXPECT_LE(*std::max_element(inclination.begin(), inclination.end()), 15.75);
  // Nothing tripped on the way: neither a drive fault nor a late inclination.
  const std::vector<double> quick_stop = Recorded(output, "neck_quick_stop.csv");
  ASSERT_FALSE(quick_stop.empty());
  EXPECT_EQ(*std::max_element(quick_stop.begin(), quick_stop.end()), 0.0) << controller.err();

  // The plant dies: the interlock trips (the inclination silent for 0.1 s, or a drive's lost
  // heartbeat) and latches the quick stop; the liveliness lease (250 ms) holds the IMU loop.
  plant.Signal(SIGKILL);
  plant.Wait(30s);
  ASSERT_TRUE(controller.WaitForStderr("tripped: ", 30s)) << controller.err();
  ASSERT_TRUE(
      controller.WaitForStderr("component \"inclination_loop\" (std/FractionalPi) held ", 30s))
      << controller.err();
  EXPECT_TRUE(WaitForRecording(
      output, "neck_quick_stop.csv", 10s,
      [](const std::vector<double>& values) { return !values.empty() && values.back() == 1.0; }))
      << controller.err();

  controller.Signal(SIGINT);
  const ProcessResult ended = controller.Wait(30s);
  EXPECT_EQ(ended.exit_code, 0) << ended.err;
}

}  // namespace
}  // namespace plexus
