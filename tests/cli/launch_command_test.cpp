// `plexus launch` and `plexus check SYSTEM` as users run them: the real executable running real
// `plexus run` children (in-process graphs, --no-dds, so that no test shares a DDS domain), real
// SIGINT, real exit codes. Readiness is a condition, never a guessed time: a process is running
// once its recorder has written a data row.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "support/files.h"
#include "support/process.h"

namespace plexus {
namespace {

using testing::ChildProcess;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::LinesOf;
using testing::ProcessResult;
using testing::ReadFile;
using testing::RunProcess;
using ::testing::SizeIs;
using testing::TemporaryDirectory;
using namespace std::chrono_literals;

const std::string kPlexus = std::string(PLEXUS_BINARY_DIR) + "/bin/plexus";

// A square wave recorded to CSV: its recorder's file has a data row once the run is under way.
const char* kRecordedGraph = R"(<graph name="recorded">
  <topic name="signal" reliability="best_effort"/>
  <component name="wave" type="std/SignalSource" rate="100">
    <output port="y" topic="signal"/>
  </component>
  <component name="recorder" type="std/CsvRecorder" rate="100">
    <input port="in" topic="signal"/>
  </component>
</graph>
)";
// Reads "signal" reliably.
const char* kReaderGraph = R"(<graph name="reader">
  <topic name="signal" reliability="reliable"/>
  <component name="gain" type="std/Gain">
    <input port="u" topic="signal"/>
    <output port="y" topic="scaled"/>
  </component>
</graph>
)";

class LaunchCommand : public ::testing::Test {
 protected:
  LaunchCommand() {
    std::ofstream(directory_ / "recorded.xml") << kRecordedGraph;
    std::ofstream(directory_ / "reader.xml") << kReaderGraph;
  }

  std::string WriteSystem(const std::string& text) {
    const std::string path = directory_ / "system.xml";
    std::ofstream(path) << text;
    return path;
  }

  // A process of recorded.xml on the wall clock, in process only, recording to DIR/NAME.
  std::string Recorded(const std::string& name, const std::string& extra = "") {
    return "  <process name=\"" + name + "\" graph=\"recorded.xml\" " + extra +
           "><arg value=\"--no-dds\"/><arg value=\"--output-dir\"/><arg value=\"" +
           (directory_ / name) + "\"/></process>\n";
  }

  // Whether NAME's recorder has written a data row (a header and at least one line).
  bool Running(const std::string& name) const {
    return LinesOf(ReadFile(directory_ / (name + "/signal.csv"))).size() >= 2;
  }

  TemporaryDirectory directory_;
};

std::vector<std::string> Matching(const std::string& text, const std::string& part) {
  std::vector<std::string> found;
  for (const std::string& line : LinesOf(text)) {
    if (line.find(part) != std::string::npos) found.push_back(line);
  }
  return found;
}

TEST_F(LaunchCommand, CheckPrintsTheSystemAndLaunchRunsItWithPrefixedOutput) {
  // Recording into the test's directory, as every system here: never into $HOME's run directories.
  const std::string system = WriteSystem(R"(<system name="pair">
  <arg value="--no-dds"/>
  <arg value="--sim"/>
  <process name="once" graph="recorded.xml"><arg value="--duration"/><arg value="0.5"/>
    <arg value="--output-dir"/><arg value="once"/></process>
  <process name="twice" graph="recorded.xml" restart="always" max_restarts="1" restart_delay_ms="0">
    <arg value="--duration"/><arg value="0.2"/><arg value="--output-dir"/><arg value="twice"/>
  </process>
</system>
)");
  ProcessResult checked = RunProcess({kPlexus, "check", system});
  EXPECT_EQ(checked.exit_code, 0) << checked.err;
  EXPECT_THAT(checked.out,
              HasSubstr("system \"pair\": 2 processes\n  process \"once\": plexus "
                        "run " +
                        (directory_ / "recorded.xml") +
                        " --no-dds --sim --duration 0.5 --output-dir once\n    restart "
                        "never, stop timeout 5000 ms\n"));
  EXPECT_THAT(checked.out, HasSubstr("restart always (at most 1, after 0 ms)"));

  const ProcessResult launched = RunProcess(
      {"/bin/sh", "-c", "cd " + directory_.str() + " && exec " + kPlexus + " launch " + system}, {},
      60s);
  EXPECT_EQ(launched.exit_code, 0) << launched.err;
  EXPECT_THAT(Matching(launched.out, "ran graph"),
              ::testing::UnorderedElementsAre(
                  HasSubstr("once  | ran graph \"recorded\" for 0.500 s of simulated time"),
                  HasSubstr("twice | ran graph \"recorded\" for 0.200 s of simulated time"),
                  HasSubstr("twice | ran graph \"recorded\" for 0.200 s of simulated time")));
  EXPECT_THAT(LinesOf(launched.err).back(), "plexus launch: all 2 processes ended cleanly");
}

TEST_F(LaunchCommand, CheckRefusesTopicsBetweenProcessesThatCannotMatch) {
  // Over DDS (nothing runs: the check refuses it first).
  const std::string system = WriteSystem(R"(<system>
  <process name="source" graph="recorded.xml"/>
  <process name="sink" graph="reader.xml"/>
</system>
)");
  for (const char* verb : {"check", "launch"}) {
    const ProcessResult result = RunProcess({kPlexus, verb, system});
    EXPECT_EQ(result.exit_code, 1) << verb;
    EXPECT_THAT(result.err,
                HasSubstr(system +
                          ":3: error: topic \"signal\": the reader requests reliable, the "
                          "writer offers best_effort; process \"sink\" (" +
                          (directory_ / "reader.xml") + ":4 gain.u; <topic> at " +
                          (directory_ / "reader.xml") + ":2) reads it, process \"source\" (" +
                          (directory_ / "recorded.xml") + ":4 wave.y; <topic> at " +
                          (directory_ / "recorded.xml") + ":2) writes it"))
        << verb;
    EXPECT_THAT(result.err, HasSubstr("plexus: " + system + ": 1 error, nothing was run"));
    EXPECT_THAT(result.err, ::testing::Not(HasSubstr("started"))) << verb;
  }
}

TEST_F(LaunchCommand, ArgumentsAreCheckedAsPlexusRunWouldBeforeAnythingStarts) {
  const std::string system = WriteSystem(R"(<system>
  <process name="typo" graph="recorded.xml"><arg value="--duraton"/><arg value="1"/></process>
</system>
)");
  const ProcessResult result = RunProcess({kPlexus, "launch", system});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_THAT(result.err, HasSubstr(system + ":2: error: process \"typo\": arguments of plexus "
                                             "run: unknown option --duraton; valid options: "
                                             "--sim --rate --duration"));
}

TEST_F(LaunchCommand, SigintStopsTheProcessesInReverseOrder) {
  const std::string system = WriteSystem("<system>\n" + Recorded("first") + Recorded("second") +
                                         Recorded("third") + "</system>\n");
  ChildProcess launch({kPlexus, "launch", system});
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (!(Running("first") && Running("second") && Running("third")) &&
         std::chrono::steady_clock::now() < deadline) {
    launch.WaitForStdout("never printed", 20ms);  // reads its output meanwhile
  }
  ASSERT_TRUE(Running("first") && Running("second") && Running("third")) << launch.err();
  launch.Signal(SIGINT);
  const ProcessResult result = launch.Wait(60s);
  EXPECT_EQ(result.exit_code, 0) << result.err;
  // Each run says what ran as it stops: the last process of the file first.
  EXPECT_THAT(Matching(result.out, "ran graph"),
              ElementsAre(HasSubstr("third  | ran graph"), HasSubstr("second | ran graph"),
                          HasSubstr("first  | ran graph")));
  EXPECT_THAT(Matching(result.err, "stopping \""),
              ElementsAre(HasSubstr("\"third\""), HasSubstr("\"second\""), HasSubstr("\"first\"")));
}

TEST_F(LaunchCommand, TheExitCodeNamesTheProcessThatFailed) {
  // The second process' recorder cannot make its directory under a file: its run fails.
  const std::string blocked = directory_ / "recorded.xml/sub";
  const std::string system = WriteSystem(
      "<system>\n" + Recorded("healthy") +
      "  <process name=\"broken\" graph=\"recorded.xml\" restart=\"on-failure\" "
      "max_restarts=\"1\" restart_delay_ms=\"0\"><arg value=\"--no-dds\"/><arg value=\"--sim\"/>"
      "<arg value=\"--output-dir\"/><arg value=\"" +
      blocked + "\"/></process>\n</system>\n");
  const ProcessResult result = RunProcess({kPlexus, "launch", system}, {}, 60s);
  EXPECT_EQ(result.exit_code, 12) << result.err;
  EXPECT_THAT(Matching(result.out, "broken  | plexus: component \"recorder\""), SizeIs(2));
  // The healthy one is stopped (when the broken one fails for good it may still be starting, so
  // whether it printed its summary depends on the machine's load; that it was stopped does not).
  EXPECT_THAT(Matching(result.err, "stopping \"healthy\""), SizeIs(1)) << result.err;
  EXPECT_EQ(LinesOf(result.err).back(),
            "plexus launch: failed: process \"broken\" (the 2nd in the system file) exited with "
            "code 1 after 1 restart; exit code 12");
}

TEST_F(LaunchCommand, OnlyTheProcessesOfThisMachineRun) {
  const std::string system = WriteSystem(R"(<system>
  <machine name="laptop" address="10.0.0.1"/>
  <machine name="robot" address="10.0.0.2"/>
  <arg value="--no-dds"/>
  <arg value="--sim"/>
  <arg value="--duration"/>
  <arg value="0.1"/>
  <arg value="--output-dir"/>
  <arg value="runs"/>
  <process name="control" machine="laptop" graph="recorded.xml"/>
  <process name="drives" machine="robot" graph="recorded.xml"/>
</system>
)");
  ProcessResult result = RunProcess({"/bin/sh", "-c",
                                     "cd " + directory_.str() + " && exec " + kPlexus + " launch " +
                                         system + " --machine robot"});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.err, HasSubstr("plexus launch: skipping \"control\": it runs on machine "
                                    "\"laptop\""));
  EXPECT_THAT(Matching(result.out, "ran graph"), ElementsAre(HasSubstr("drives | ran graph")));
  result = RunProcess({kPlexus, "launch", system, "--machine", "robt"});
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_THAT(result.err, HasSubstr("--machine \"robt\" is not a machine of " + system +
                                    "; did you mean \"robot\"? its machines: laptop, robot"));
}

}  // namespace
}  // namespace plexus
