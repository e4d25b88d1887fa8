// Peers over DDS, as users meet them: two real `plexus` hosts, one writing a topic the other's
// controller reads. When the writer's process is killed, the reader must notice within the
// topic's liveliness lease, hold the controller at its safe value, say so in its log and on
// plexus/diagnostics, and resume when a writer comes back. Each test has a domain of its own.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>

#include "support/files.h"
#include "support/process.h"

namespace plexus {
namespace {

using testing::CellsOf;
using testing::ChildProcess;
using ::testing::HasSubstr;
using testing::LinesOf;
using testing::ProcessResult;
using testing::ReadFile;
using testing::TemporaryDirectory;
using namespace std::chrono_literals;

const std::string kPlexus = std::string(PLEXUS_BINARY_DIR) + "/bin/plexus";

// The writer: a constant 0.5 on "measurement", asserting its liveliness every 50 ms.
constexpr const char* kWriterGraph = R"(<graph name="sensor">
  <topic name="measurement" liveliness_ms="200"/>
  <component name="sensor" type="std/SignalSource" rate="100">
    <param name="amplitude" value="0.5"/>
    <output port="y" topic="measurement"/>
  </component>
</graph>
)";

// The reader: a P controller on a constant reference 1 and the remote measurement, its command
// recorded. While the measurement comes, the command is 1 - 0.5; held, it is the safe value 0.
constexpr const char* kReaderGraph = R"(<graph name="controller">
  <topic name="measurement" liveliness_ms="200"/>
  <component name="reference" type="std/SignalSource" rate="100">
    <output port="y" topic="reference"/>
  </component>
  <component name="pid" type="std/Pid" rate="100">
    <param name="kp" value="1"/>
    <input port="reference" topic="reference"/>
    <input port="measurement" topic="measurement"/>
    <output port="command" topic="command"/>
  </component>
  <component name="recorder" type="std/CsvRecorder" rate="100">
    <input port="in" topic="command"/>
  </component>
</graph>
)";

std::string Write(const TemporaryDirectory& directory, const std::string& name,
                  const std::string& text) {
  const std::string path = directory / name;
  std::ofstream(path) << text;
  return path;
}

// The recorded commands, of complete rows only: the file may still be being written.
std::vector<double> Commands(const TemporaryDirectory& directory) {
  std::vector<double> values;
  std::string text = ReadFile(directory / "command.csv");
  text.erase(text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1);
  const std::vector<std::string> lines = LinesOf(text);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (!lines[i].empty()) values.push_back(std::stod(CellsOf(lines[i]).back()));
  }
  return values;
}

bool HasCommand(const TemporaryDirectory& directory, double value) {
  if (!std::filesystem::exists(directory / "command.csv")) return false;
  const std::vector<double> commands = Commands(directory);
  return std::find(commands.begin(), commands.end(), value) != commands.end();
}

TEST(DdsPeers, AKilledWriterHoldsItsReadersAtTheirSafeValuesUntilAWriterReturns) {
  TemporaryDirectory directory;
  const std::string domain = "166";
  const std::string writer_graph = Write(directory, "sensor.xml", kWriterGraph);
  // Debug, for the lines that say the writer was matched and is alive.
  ChildProcess reader({kPlexus, "run", Write(directory, "controller.xml", kReaderGraph), "--domain",
                       domain, "--output-dir", directory.str()},
                      {"PLEXUS_LOG_LEVEL=debug"});
  // Without a supervisor, the process killed is the host itself.
  auto writer = std::make_unique<ChildProcess>(
      std::vector<std::string>{kPlexus, "run", writer_graph, "--domain", domain, "--no-supervisor",
                               "--output-dir", directory.str()},
      std::vector<std::string>{"PLEXUS_LOG_LEVEL=debug"});
  // Matched on both sides, and alive: liveliness reports the loss of a writer that was once seen
  // alive.
  ASSERT_TRUE(reader.WaitForStderr("topic \"measurement\": matched a writer of plexus/sensor", 60s))
      << reader.err();
  ASSERT_TRUE(writer->WaitForStderr("topic \"measurement\": matched a reader (1 in all)", 60s))
      << writer->err();
  ASSERT_TRUE(reader.WaitForStderr("1 alive (+1)", 60s)) << reader.err();
  // And measured: the controller has acted on a sample (the recorder flushes every 100 ms).
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (!HasCommand(directory, 0.5) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_TRUE(HasCommand(directory, 0.5));

  writer->Signal(SIGKILL);
  writer->Wait(30s);
  ASSERT_TRUE(reader.WaitForStderr("lost its liveliness", 30s)) << reader.err();
  EXPECT_THAT(reader.err(), HasSubstr("[WARN] [dds] topic \"measurement\": its writer in "
                                      "plexus/sensor (pid "));
  EXPECT_THAT(reader.err(), HasSubstr("lost its liveliness (no sign of life for the topic's 200 "
                                      "ms lease); its readers here are held until a sample "
                                      "comes"));
  ASSERT_TRUE(reader.WaitForStderr("[WARN] [host] component \"pid\" (std/Pid) held ", 30s));
  EXPECT_THAT(reader.err(), HasSubstr("its required input measurement (topic measurement) lost "
                                      "its writer or missed its deadline; not stepped until a "
                                      "sample comes, safe values written: command"));

  // Held on plexus/diagnostics too.
  const ProcessResult diagnostics = testing::RunProcess(
      {kPlexus, "topic", "echo", "plexus/diagnostics", "--domain", domain, "-n", "4"});
  EXPECT_THAT(diagnostics.out, HasSubstr("held: true"));
  EXPECT_THAT(diagnostics.out, HasSubstr("held_by: \"measurement (topic measurement)\""));

  writer = std::make_unique<ChildProcess>(
      std::vector<std::string>{kPlexus, "run", writer_graph, "--domain", domain, "--no-supervisor",
                               "--output-dir", directory.str()});
  ASSERT_TRUE(reader.WaitForStderr("component \"pid\" (std/Pid) resumed ", 60s)) << reader.err();
  writer->Signal(SIGINT);
  writer->Wait(30s);
  reader.Signal(SIGINT);
  const ProcessResult ended = reader.Wait(30s);
  EXPECT_EQ(ended.exit_code, 0) << ended.err;

  // The command: 0 until a measurement comes, 0.5 while measured, the safe value 0 while held,
  // 0.5 again after.
  const std::vector<double> commands = Commands(directory);
  const auto measured = std::find(commands.begin(), commands.end(), 0.5);
  ASSERT_NE(measured, commands.end());
  const auto held = std::find(measured, commands.end(), 0.0);
  ASSERT_NE(held, commands.end());
  EXPECT_NE(std::find(held, commands.end(), 0.5), commands.end());
}

TEST(DdsPeers, AWriterThatFallsSilentMissesTheDeadlineAndHoldsItsReaders) {
  TemporaryDirectory directory;
  const std::string domain = "167";
  // test/Misbehaving writes its step index, then faults at step 100: its safe value -1 goes out,
  // then nothing more.
  const std::string writer_graph = Write(directory, "silent.xml", R"(<graph name="silent">
  <topic name="measurement" deadline_ms="50"/>
  <component name="bad" type="test/Misbehaving" rate="100">
    <param name="call" value="step"/>
    <param name="how" value="error"/>
    <param name="after_steps" value="100"/>
    <output port="out" topic="measurement"/>
  </component>
</graph>
)");
  std::string reader_graph = kReaderGraph;
  const std::string lease = "liveliness_ms=\"200\"";
  reader_graph.replace(reader_graph.find(lease), lease.size(), "deadline_ms=\"50\"");
  ChildProcess reader({kPlexus, "run", Write(directory, "controller.xml", reader_graph), "--domain",
                       domain, "--output-dir", directory.str()});
  ChildProcess writer({kPlexus, "run", writer_graph, "--domain", domain, "--plugin",
                       PLEXUS_MISBEHAVING_PLUGIN_FILE, "--output-dir", directory.str()});
  ASSERT_TRUE(writer.WaitForStderr("faulted in Step()", 60s)) << writer.err();
  ASSERT_TRUE(
      reader.WaitForStderr("[WARN] [dds] topic \"measurement\": no sample within its 50 "
                           "ms deadline; its readers here are held until a sample comes",
                           30s))
      << reader.err();
  EXPECT_TRUE(reader.WaitForStderr("[WARN] [host] component \"pid\" (std/Pid) held ", 30s));
  EXPECT_TRUE(
      writer.WaitForStderr("[WARN] [dds] topic \"measurement\": this host wrote nothing "
                           "within the topic's 50 ms deadline",
                           30s))
      << writer.err();
  writer.Signal(SIGINT);
  reader.Signal(SIGINT);
  EXPECT_EQ(reader.Wait(30s).exit_code, 0);
  EXPECT_EQ(writer.Wait(30s).exit_code, 1);  // it faulted
  const std::vector<double> commands = Commands(directory);
  ASSERT_FALSE(commands.empty());
  EXPECT_EQ(commands.back(), 0.0);
}

}  // namespace
}  // namespace plexus
