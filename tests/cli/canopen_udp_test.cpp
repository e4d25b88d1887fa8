// configs/canopen/three_drives_udp.xml against plexus_ipos_sim in another process, over the
// cannelloni UDP tunnel on loopback, on the wall clock: the three drives are verified, reach
// Operation enabled, follow their trajectories and nothing faults; the simulator reports no
// malformed frame and ends cleanly on SIGTERM. The ports are free ones the kernel picked, so the
// test runs beside anything else; the assertions are a `plexus test` file (clock="wall") written
// into a temporary directory, which sets the graph's bus URLs to those ports.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <fstream>
#include <numbers>
#include <string>

#include "support/files.h"
#include "support/process.h"
#include "support/udp_ports.h"

namespace plexus {
namespace {

using testing::ChildProcess;
using testing::FreeUdpPorts;
using ::testing::HasSubstr;
using ::testing::Not;
using testing::ProcessResult;
using testing::RunProcess;
using testing::TemporaryDirectory;

const std::string kPlexus = std::string(PLEXUS_BINARY_DIR) + "/bin/plexus";
const std::string kIposSim = std::string(PLEXUS_BINARY_DIR) + "/bin/plexus_ipos_sim";
const std::string kGraph = std::string(PLEXUS_SOURCE_DIR) + "/configs/canopen/three_drives_udp.xml";

std::string Tunnel(int remote_port) {
  return "cannelloni:udp://127.0.0.1:" + std::to_string(remote_port);
}

// The trajectories of configs/canopen/three_drives_control.xml: A (1 - cos(2 pi f t)) deg.
struct Trajectory {
  double amplitude_deg;
  double frequency_hz;
  double PeakVelocity() const { return 2 * std::numbers::pi * frequency_hz * amplitude_deg; }
};
constexpr Trajectory kTrajectories[] = {{20, 0.1}, {15, 0.15}, {10, 0.2}};

// The test file. Bounds: bring-up within 3 s (0.67 s in lockstep; the wall clock adds the UDP
// round trips and a loaded machine's scheduling); the reported position within twice
// three_drives_sim.test.xml's lockstep bound of the target (0.16 V_max: 80 ms of lag more, room
// for late steps of either process), and the lockstep bound itself on average; no fault, every
// heartbeat alive. A unit or gear mistake is off by tens of degrees; a dead tunnel never gets past
// NMT.
std::string TestFile(int graph_port, int simulator_port) {
  std::string text = "<test name=\"canopen_udp\" graph=\"" + kGraph +
                     "\" duration=\"6\" clock=\"wall\">\n"
                     "  <set param=\"master.bus\" value=\"" +
                     Tunnel(simulator_port) + "?local=" + std::to_string(graph_port) + "\"/>\n";
  for (int node = 1; node <= 3; ++node) {
    const std::string drive = "drive" + std::to_string(node);
    const double peak = kTrajectories[node - 1].PeakVelocity();
    text += "  <set param=\"" + drive + ".bus\" value=\"" + Tunnel(simulator_port) + "\"/>\n";
    text += "  <expect_settles topic=\"" + drive +
            "/status\" field=\"phase\" target=\"4\" band=\"0\" within=\"3\"/>\n";
    text += "  <expect_settles topic=\"" + drive +
            "/status\" field=\"state\" target=\"4\" band=\"0\" within=\"3\"/>\n";
    text += "  <expect_value topic=\"" + drive +
            "/status\" field=\"fault_reason\" at=\"6\" equals=\"0\" tolerance=\"0\"/>\n";
    text += "  <expect_error topic=\"" + drive + "/position_deg\" field=\"value\" " +
            "reference_topic=\"" + drive + "/target_deg\" metric=\"max\" max=\"" +
            std::to_string(0.16 * peak) + "\" from=\"3.5\"/>\n";
    text += "  <expect_error topic=\"" + drive + "/position_deg\" field=\"value\" " +
            "reference_topic=\"" + drive + "/target_deg\" metric=\"mean_abs\" max=\"" +
            std::to_string(0.08 * peak) + "\" from=\"3.5\"/>\n";
    const std::string node_health = "nodes[" + std::to_string(node - 1) + "]";
    text += "  <expect_value topic=\"canopen_demo/bus_health\" field=\"" + node_health +
            ".heartbeat\" at=\"6\" equals=\"1\" tolerance=\"0\"/>\n";
    text += "  <expect_value topic=\"canopen_demo/bus_health\" field=\"" + node_health +
            ".heartbeat_faults\" at=\"6\" equals=\"0\" tolerance=\"0\"/>\n";
  }
  text +=
      "  <expect_value topic=\"canopen_demo/bus_health\" field=\"bus_off\" at=\"6\" "
      "equals=\"0\" tolerance=\"0\"/>\n"
      "</test>\n";
  return text;
}

TEST(CanopenUdpTest, ThreeDrivesFollowTheirTrajectoriesThroughTheTunnel) {
  TemporaryDirectory directory;
  const auto [graph_port, simulator_port] = FreeUdpPorts();
  const std::string test_file = directory / "canopen_udp.test.xml";
  std::ofstream(test_file) << TestFile(graph_port, simulator_port);

  ChildProcess simulator({kIposSim, "--bus",
                          Tunnel(graph_port) + "?local=" + std::to_string(simulator_port), "--node",
                          "1", "--node", "2", "--node", "3"});
  ASSERT_TRUE(simulator.WaitForStderr("plexus_ipos_sim: ready", std::chrono::seconds(20)))
      << simulator.err();

  const ProcessResult run = RunProcess({kPlexus, "test", test_file}, {}, std::chrono::seconds(60));
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_THAT(run.out, HasSubstr("22 assertions, 22 passed, 0 failed")) << run.out << run.err;

  simulator.Signal(SIGTERM);
  const ProcessResult ended = simulator.Wait(std::chrono::seconds(10));
  EXPECT_EQ(ended.exit_code, 0) << ended.err;
  EXPECT_THAT(ended.err, HasSubstr("plexus_ipos_sim: stopped"));
  // The simulator prints each malformed frame it got (FrameErrorText): none over the tunnel.
  EXPECT_EQ(testing::LinesOf(ended.err).size(), 2u) << ended.err;
}

// The same file against a port nobody serves: the bring-up must fail by its boot timeout and
// the file's assertions say so, which shows they can fail.
TEST(CanopenUdpTest, WithoutTheSimulatorTheAssertionsFail) {
  TemporaryDirectory directory;
  const auto [graph_port, simulator_port] = FreeUdpPorts();
  const std::string test_file = directory / "canopen_udp.test.xml";
  std::ofstream(test_file) << TestFile(graph_port, simulator_port);
  const ProcessResult run = RunProcess({kPlexus, "test", test_file}, {}, std::chrono::seconds(60));
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_THAT(run.out, HasSubstr("FAIL")) << run.out;
  EXPECT_THAT(run.out, Not(HasSubstr("0 failed"))) << run.out;
  EXPECT_THAT(run.err, HasSubstr("no boot-up frame")) << run.err;
}

}  // namespace
}  // namespace plexus
