// plexus param list|get|set against live hosts (`plexus run` of the example loop), on loopback:
// changes that reach the running graph, the host's log and a recording; refusals that say why; a
// lockstep change at the graph time asked for. DDS domain ids 110-113 (the range 235-249 assigned
// for this work is beyond Fast DDS' largest, 232).
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "monitor/mcap.h"
#include "plexus/msg/parameters.h"
#include "support/files.h"
#include "support/process.h"

namespace plexus {
namespace {

using testing::ChildProcess;
using ::testing::HasSubstr;
using ::testing::MatchesRegex;
using testing::ProcessResult;
using testing::RunProcess;
using testing::TemporaryDirectory;

const std::string kPlexus = std::string(PLEXUS_BINARY_DIR) + "/bin/plexus";
const std::string kExample = std::string(PLEXUS_SOURCE_DIR) + "/configs/examples/closed_loop.xml";
const std::string kNode = "plexus/closed_loop";

// The example loop on the wall clock for a minute, on `domain`.
ChildProcess RunExample(const TemporaryDirectory& output, const std::string& domain,
                        std::vector<std::string> extra = {}) {
  std::vector<std::string> argv = {kPlexus,      "run", kExample,       "--domain",  domain,
                                   "--duration", "60",  "--output-dir", output.str()};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return ChildProcess(argv);
}

// `timeout_s`: how long the verb waits for its answer (it ends as soon as the answer comes).
ProcessResult Param(const std::vector<std::string>& arguments, const std::string& domain,
                    const std::string& timeout_s = "30") {
  std::vector<std::string> argv = {kPlexus, "param"};
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  for (const std::string& option :
       {std::string("--domain"), domain, std::string("--timeout"), timeout_s}) {
    argv.push_back(option);
  }
  return RunProcess(argv);
}

TEST(Param, ListShowsValuesTypesRangesAndWhatCanChange) {
  TemporaryDirectory output;
  ChildProcess host = RunExample(output, "110");
  const ProcessResult list = Param({"list", kNode}, "110");
  ASSERT_EQ(list.exit_code, 0) << list.err;
  EXPECT_THAT(list.out, HasSubstr(kNode + " (pid "));
  EXPECT_THAT(list.out, MatchesRegex("(.|\n)*\n  reference.amplitude +real +1 +any +yes\n(.|\n)*"));
  EXPECT_THAT(list.out, MatchesRegex("(.|\n)*\n  controller.kp +real +4 +>= 0 +no\n(.|\n)*"));
  EXPECT_THAT(
      list.out,
      MatchesRegex("(.|\n)*\n  reference.waveform +enum +square +step \\| ramp \\| sine \\| square "
                   "\\| chirp +no\n(.|\n)*"));

  const ProcessResult get = Param({"get", kNode + "/controller.kp"}, "110");
  ASSERT_EQ(get.exit_code, 0) << get.err;
  EXPECT_EQ(get.out, "4\n");
}

TEST(Param, SetChangesTheRunningGraphAndSaysSoInTheHostsLog) {
  TemporaryDirectory output;
  ChildProcess host = RunExample(output, "111");
  const ProcessResult set = Param({"set", kNode + "/reference.amplitude", "2.5"}, "111");
  ASSERT_EQ(set.exit_code, 0) << set.err;
  EXPECT_THAT(set.out, MatchesRegex(kNode + " \\(pid [0-9]+ on .*\\): reference.amplitude set to "
                                            "2.5 \\(was 1\\) at [0-9.]+ s into the run\n"));
  EXPECT_TRUE(host.WaitForStderr(
      "component \"reference\" (std/SignalSource) parameter \"amplitude\" changed from 1 to 2.5",
      std::chrono::seconds(20)))
      << host.err();
  EXPECT_EQ(Param({"get", kNode + "/reference.amplitude"}, "111").out, "2.5\n");
  // The square wave's samples from now on: +-2.5.
  const ProcessResult echo = RunProcess({kPlexus, "topic", "echo", "setpoint", "--once", "--field",
                                         "value", "--domain", "111", "--timeout", "30"});
  ASSERT_EQ(echo.exit_code, 0) << echo.err;
  EXPECT_THAT(echo.out, MatchesRegex("-?2.5\n---\n"));
}

TEST(Param, RefusedChangesSayWhyAndNameTheValidChoices) {
  TemporaryDirectory output;
  ChildProcess host = RunExample(output, "112");
  const ProcessResult fixed = Param({"set", kNode + "/controller.kp", "5"}, "112");
  EXPECT_EQ(fixed.exit_code, 1);
  EXPECT_THAT(fixed.err, HasSubstr("component \"controller\" (std/Pid) parameter \"kp\" cannot "
                                   "change at run time (std/Pid does not declare it "
                                   "runtime_changeable)"));
  const ProcessResult bad = Param({"set", kNode + "/reference.amplitude", "loud"}, "112");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_THAT(bad.err, HasSubstr("component \"reference\" (std/SignalSource) parameter "
                                 "\"amplitude\": value \"loud\" is not a real number"));
  const ProcessResult typo = Param({"get", kNode + "/reference.amplitud"}, "112");
  EXPECT_EQ(typo.exit_code, 1);
  EXPECT_THAT(typo.err, HasSubstr("has no parameter \"amplitud\"; did you mean \"amplitude\"?"));
  const ProcessResult component = Param({"get", kNode + "/refrence.amplitude"}, "112");
  EXPECT_EQ(component.exit_code, 1);
  EXPECT_THAT(component.err,
              HasSubstr("this host has no component \"refrence\"; did you mean \"reference\"?"));
  // A node that never appears is looked for until --timeout.
  const ProcessResult node =
      RunProcess({kPlexus, "param", "get", "plexus/closed_lop/reference.amplitude", "--domain",
                  "112", "--timeout", "5"});
  EXPECT_EQ(node.exit_code, 1);
  EXPECT_THAT(node.err, HasSubstr("no Plexus host named \"plexus/closed_lop\" on the domain; did "
                                  "you mean \"plexus/closed_loop\"?"));
  const ProcessResult address = Param({"get", "controller.kp"}, "112");
  EXPECT_EQ(address.exit_code, 3);
  EXPECT_THAT(address.err, HasSubstr("\"controller.kp\" is not NODE/COMPONENT.PARAMETER"));
  // Nothing changed.
  EXPECT_EQ(Param({"get", kNode + "/reference.amplitude"}, "112").out, "1\n");
}

// Polls `done` until it holds or `timeout` passes; whether it holds.
bool WaitFor(const std::function<bool()>& done, std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return true;
}

std::vector<msg::ParameterEvent> RecordedEvents(const std::string& path) {
  std::vector<msg::ParameterEvent> events;
  auto reader = monitor::McapReader::Open(path);
  if (!reader.ok()) return events;
  for (;;) {
    auto next = reader->Next();
    if (!next.ok() || *next == nullptr) return events;
    if (reader->channels().at((*next)->channel_id).topic != "plexus/parameter_events") continue;
    std::vector<char> bytes((*next)->data.begin(), (*next)->data.end());
    eprosima::fastcdr::FastBuffer buffer(bytes.data(), bytes.size());
    eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                               eprosima::fastcdr::Cdr::DDS_CDR);
    cdr.read_encapsulation();
    events.emplace_back().deserialize(cdr);
  }
}

TEST(Param, ALockstepChangeLandsAtTheGraphTimeAskedForAndIsRecorded) {
  TemporaryDirectory output;
  // Lockstep at twice real time, so that the run is still short of 30 s when the set comes.
  ChildProcess host = RunExample(output, "113", {"--sim", "--rate", "2"});
  const std::string path = output / "events.mcap";
  ChildProcess record(
      {kPlexus, "record", "plexus/parameter_events", "-o", path, "--domain", "113"});
  ASSERT_TRUE(
      record.WaitForStderr("recording \"plexus/parameter_events\"", std::chrono::seconds(30)))
      << record.err();
  // Answered when the run reaches 30 s of graph time: 15 s away at twice real time, but a loaded
  // machine (or ThreadSanitizer) may not keep that pace, so the answer may take longer.
  const ProcessResult set =
      Param({"set", kNode + "/reference.offset", "0.25", "--at", "30"}, "113", "120");
  ASSERT_EQ(set.exit_code, 0) << set.err;
  EXPECT_THAT(set.out, HasSubstr("reference.offset set to 0.25 (was 0) at 30.000 s into the run"));
  ASSERT_TRUE(WaitFor([&] { return !RecordedEvents(path).empty(); }, std::chrono::seconds(30)));
  record.Signal(SIGINT);
  ASSERT_EQ(record.Wait(std::chrono::seconds(20)).exit_code, 0);
  const std::vector<msg::ParameterEvent> events = RecordedEvents(path);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].header().stamp_ns(), 30'000'000'000u) << "graph time of the tick";
  EXPECT_EQ(events[0].node().to_string(), kNode);
  EXPECT_EQ(events[0].component_name().to_string(), "reference");
  EXPECT_EQ(events[0].parameter().to_string(), "offset");
  EXPECT_EQ(events[0].old_value().to_string(), "0");
  EXPECT_EQ(events[0].new_value().to_string(), "0.25");
}

}  // namespace
}  // namespace plexus
