// A partitioned graph as users run it (docs/deployment.md, "Placing components on hosts"): one
// graph file started twice, `plexus run GRAPH --host robot` and `--host pc`, on a domain of its
// own. The measurement crosses from robot to pc over DDS with its declared QoS, the controller on
// pc acts on it, and when robot's process dies the controller is held at its safe value.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "support/files.h"
#include "support/process.h"

namespace plexus {
namespace {

using testing::CellsOf;
using testing::ChildProcess;
using ::testing::HasSubstr;
using testing::LinesOf;
using ::testing::Not;
using testing::ProcessResult;
using testing::ReadFile;
using testing::TemporaryDirectory;
using namespace std::chrono_literals;

const std::string kPlexus = std::string(PLEXUS_BINARY_DIR) + "/bin/plexus";

// The sensor on "robot" writes a constant 0.5; a P controller on "pc" reads it against a constant
// reference 1, so its command is 0.5 while measured and its safe value 0 while held.
constexpr const char* kGraph = R"(<graph name="loop" domain="190">
  <host name="robot"/>
  <host name="pc"/>
  <topic name="measurement" reliability="reliable" depth="4" liveliness_ms="200"/>
  <component name="sensor" type="std/SignalSource" rate="100" host="robot">
    <param name="amplitude" value="0.5"/>
    <output port="y" topic="measurement"/>
  </component>
  <component name="reference" type="std/SignalSource" rate="100" host="pc">
    <output port="y" topic="reference"/>
  </component>
  <component name="pid" type="std/Pid" rate="100" host="pc">
    <param name="kp" value="1"/>
    <input port="reference" topic="reference"/>
    <input port="measurement" topic="measurement"/>
    <output port="command" topic="command"/>
  </component>
  <component name="recorder" type="std/CsvRecorder" rate="100" host="pc">
    <input port="in" topic="command"/>
  </component>
</graph>
)";

// The recorded commands, of complete rows only: the file may still be being written.
std::vector<double> Commands(const TemporaryDirectory& directory) {
  std::vector<double> values;
  const std::string file = directory / "command.csv";
  if (!std::filesystem::exists(file)) return values;
  std::string text = ReadFile(file);
  text.erase(text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1);
  const std::vector<std::string> lines = LinesOf(text);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (!lines[i].empty()) values.push_back(std::stod(CellsOf(lines[i]).back()));
  }
  return values;
}

bool WaitForCommand(const TemporaryDirectory& directory, double value) {
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (std::chrono::steady_clock::now() < deadline) {
    const std::vector<double> commands = Commands(directory);
    if (std::find(commands.begin(), commands.end(), value) != commands.end()) return true;
    std::this_thread::sleep_for(10ms);  // polling the file, not waiting on time
  }
  return false;
}

TEST(Partition, TwoHostsOfOneGraphTalkOverDdsWithTheDeclaredQosAndALostHostHoldsItsReaders) {
  TemporaryDirectory directory;  // the graph, and what robot's part writes (nothing)
  TemporaryDirectory pc_dir;     // pc's recording
  const std::string graph = directory / "loop.xml";
  std::ofstream(graph) << kGraph;
  ChildProcess pc({kPlexus, "run", graph, "--host", "pc", "--output-dir", pc_dir.str()},
                  {"PLEXUS_LOG_LEVEL=debug"});
  // Without a supervisor, the process killed is the host itself.
  ChildProcess robot({kPlexus, "run", graph, "--host", "robot", "--no-supervisor", "--output-dir",
                      directory.str()});
  // pc's part has no writer of "measurement": it reads robot's, whose participant names its part.
  ASSERT_TRUE(pc.WaitForStderr("topic \"measurement\": matched a writer of plexus/loop@robot", 60s))
      << pc.err();
  ASSERT_TRUE(WaitForCommand(pc_dir, 0.5)) << pc.err();

  // The declared QoS on both sides, as any DDS tool sees it.
  const ProcessResult info =
      testing::RunProcess({kPlexus, "topic", "info", "measurement", "--domain", "190"});
  EXPECT_THAT(info.out, HasSubstr("1 writer, 1 reader"));
  EXPECT_THAT(info.out, HasSubstr("of plexus/loop@robot (pid "));
  EXPECT_THAT(info.out, HasSubstr("of plexus/loop@pc (pid "));
  EXPECT_THAT(info.out, HasSubstr("reliability  offered RELIABLE                     requested "
                                  "RELIABLE                     ok"));
  EXPECT_THAT(info.out, HasSubstr("liveliness   offered AUTOMATIC, lease 0.2 s       requested "
                                  "AUTOMATIC, lease 0.2 s       ok"));

  robot.Signal(SIGKILL);
  robot.Wait(30s);
  ASSERT_TRUE(pc.WaitForStderr("[WARN] [host] component \"pid\" (std/Pid) held ", 30s)) << pc.err();
  EXPECT_THAT(pc.err(), HasSubstr("topic \"measurement\": its writer in plexus/loop@robot (pid "));
  ASSERT_TRUE(WaitForCommand(pc_dir, 0.0));
  pc.Signal(SIGINT);
  const ProcessResult ended = pc.Wait(30s);
  EXPECT_EQ(ended.exit_code, 0) << ended.err;
  EXPECT_THAT(ended.out, HasSubstr("ran graph \"loop@pc\""));
  // Only pc's components ran there.
  EXPECT_THAT(ended.out, Not(HasSubstr("sensor")));
}

TEST(Partition, CheckPrintsOneHostsPartAndRunRefusesLockstepAndUnknownHosts) {
  TemporaryDirectory directory;
  const std::string graph = directory / "loop.xml";
  std::ofstream(graph) << kGraph;
  const ProcessResult part = testing::RunProcess({kPlexus, "check", graph, "--host", "robot"});
  EXPECT_EQ(part.exit_code, 0) << part.err;
  EXPECT_THAT(part.out, HasSubstr("graph \"loop@robot\""));
  EXPECT_THAT(part.out, HasSubstr("sensor (std/SignalSource), on host robot"));
  EXPECT_THAT(part.out, Not(HasSubstr("pid (std/Pid)")));

  const ProcessResult typo = testing::RunProcess({kPlexus, "check", graph, "--host", "robto"});
  EXPECT_NE(typo.exit_code, 0);
  EXPECT_THAT(typo.err, HasSubstr("--host \"robto\": graph " + graph +
                                  ":1 declares no such host; did you mean \"robot\"? its hosts: "
                                  "robot, pc"));

  const ProcessResult lockstep =
      testing::RunProcess({kPlexus, "run", graph, "--host", "pc", "--sim", "--duration", "1"});
  EXPECT_NE(lockstep.exit_code, 0);
  EXPECT_THAT(lockstep.err, HasSubstr("--sim cannot run with --host: lockstep simulated time stays "
                                      "inside one process"));
}

// The last value of a recorder's CSV file, of complete rows only.
double LastValue(const std::string& file) {
  std::string text = ReadFile(file);
  text.erase(text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1);
  const std::vector<std::string> lines = LinesOf(text);
  return lines.size() < 2 ? std::nan("") : std::stod(CellsOf(lines.back()).back());
}

// configs/pneunet/pid_two_hosts.xml: the actuator and flex sensor on "robot", the PID on "pc", the
// loop closed over DDS in both directions (duty there, angle back). The angle follows the
// reference, which it could not without both topics crossing.
TEST(Partition, ThePneuNetStackRunsSplitOverTwoHosts) {
  TemporaryDirectory robot_dir;
  TemporaryDirectory pc_dir;
  const std::string graph = std::string(PLEXUS_SOURCE_DIR) + "/configs/pneunet/pid_two_hosts.xml";
  ChildProcess robot({kPlexus, "run", graph, "--host", "robot", "--domain", "191", "--output-dir",
                      robot_dir.str()});
  const ProcessResult pc =
      testing::RunProcess({kPlexus, "run", graph, "--host", "pc", "--domain", "191", "--duration",
                           "6", "--output-dir", pc_dir.str()});
  robot.Signal(SIGINT);
  const ProcessResult robot_ended = robot.Wait(30s);
  ASSERT_EQ(pc.exit_code, 0) << pc.err;
  EXPECT_EQ(robot_ended.exit_code, 0) << robot_ended.err;
  EXPECT_THAT(robot_ended.out, HasSubstr("actuator "));
  EXPECT_THAT(robot_ended.out, Not(HasSubstr("controller ")));
  // The reference moves 45 -> ~75 deg in 6 s; the angle, from the robot, within 3 deg of it.
  const double reference = LastValue(pc_dir / "reference.csv");
  const double angle = LastValue(pc_dir / "angle.csv");
  EXPECT_GT(reference, 60.0);
  EXPECT_NEAR(angle, reference, 3.0);
}

}  // namespace
}  // namespace plexus
