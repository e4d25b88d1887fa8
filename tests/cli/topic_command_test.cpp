// plexus topic list | info | echo | hz | bw | delay | pub, run as users run them, against live
// Plexus hosts and against dds_peer, a plain Fast DDS program (tests/tools/dds_peer.cpp, no
// Plexus code in it), on loopback. Each test has a DDS domain id of its own (68-79, 87, 89, 94,
// 232).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <string>
#include <thread>

#include "support/files.h"
#include "support/process.h"

namespace plexus {
namespace {

using ::testing::AllOf;
using testing::ChildProcess;
using ::testing::HasSubstr;
using ::testing::Not;
using testing::ProcessResult;
using testing::RunProcess;
using testing::TemporaryDirectory;

const std::string kPlexus = std::string(PLEXUS_BINARY_DIR) + "/bin/plexus";
const std::string kPeer = PLEXUS_DDS_PEER;
const std::string kExample = std::string(PLEXUS_SOURCE_DIR) + "/configs/examples/closed_loop.xml";
const std::string kGraphs = std::string(PLEXUS_TEST_DATA_DIR) + "/graphs/";
const std::string kProbePlugin = PLEXUS_TEST_PLUGIN_FILE;

// The example closed loop on the wall clock (its three topics exported to DDS, 100 Hz setpoint).
ChildProcess RunExample(const std::string& domain, const TemporaryDirectory& output) {
  return ChildProcess({kPlexus, "run", kExample, "--domain", domain, "--duration", "60",
                       "--output-dir", output.str()});
}

std::size_t Count(const std::string& text, const std::string& part) {
  std::size_t count = 0;
  for (auto at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++count;
  return count;
}

TEST(TopicList, ShowsAHostsTopicsWithTypesAndCountsAndWithVItsProcess) {
  TemporaryDirectory output;
  ChildProcess host = RunExample("70", output);
  ProcessResult list = RunProcess(
      {kPlexus, "topic", "list", "--domain", "70", "--timeout", "20", "--expect", "topics>=5"});
  ASSERT_EQ(list.exit_code, 0) << list.err;
  EXPECT_THAT(list.out, AllOf(HasSubstr("setpoint [plexus::msg::Scalar] 1 writer, 0 readers"),
                              HasSubstr("plant_output [plexus::msg::Scalar] 1 writer, 0 readers"),
                              HasSubstr("plexus/log [plexus::msg::LogEntry] 1 writer")));
  EXPECT_THAT(list.err, HasSubstr("topics>=5: measured"));

  ProcessResult verbose = RunProcess({kPlexus, "topic", "list", "-v", "--domain", "70", "--timeout",
                                      "20", "--expect", "topics>=5"});
  ASSERT_EQ(verbose.exit_code, 0) << verbose.err;
  EXPECT_THAT(verbose.out, AllOf(HasSubstr("writer "), HasSubstr("of plexus/closed_loop (pid "),
                                 HasSubstr("RELIABLE, VOLATILE, deadline infinite")));
}

TEST(TopicList, AFailedExpectationExitsOneAndBadArgumentsThree) {
  ProcessResult none = RunProcess(
      {kPlexus, "topic", "list", "--domain", "71", "--timeout", "0.5", "--expect", "topics>=1"});
  EXPECT_EQ(none.exit_code, 1) << none.err;
  EXPECT_THAT(none.err, HasSubstr("topics>=1: measured 0, FAILED"));

  ProcessResult misspelt =
      RunProcess({kPlexus, "topic", "list", "--domain", "71", "--expect", "topic>=1"});
  EXPECT_EQ(misspelt.exit_code, 3);
  EXPECT_THAT(misspelt.err, HasSubstr("unknown metric \"topic\""));
  ProcessResult unknown_verb = RunProcess({kPlexus, "topic", "show"});
  EXPECT_EQ(unknown_verb.exit_code, 3);
  EXPECT_THAT(unknown_verb.err, HasSubstr("topic verbs: list, info, echo, hz, bw, delay, pub"));
  ProcessResult bad_domain = RunProcess({kPlexus, "topic", "list", "--domain", "300"});
  EXPECT_EQ(bad_domain.exit_code, 3);
  // A reader can ask for no durability that needs a persistence service; refused before DDS.
  ProcessResult persistent =
      RunProcess({kPlexus, "topic", "echo", "x", "--durability", "persistent", "--domain", "71"});
  EXPECT_EQ(persistent.exit_code, 3);
  EXPECT_THAT(persistent.err, HasSubstr("not one of VOLATILE, TRANSIENT_LOCAL"));
  ProcessResult extra = RunProcess({kPlexus, "graph", "x.svg"});
  EXPECT_EQ(extra.exit_code, 3);
  EXPECT_THAT(extra.err, HasSubstr("graph takes no arguments, not \"x.svg\""));
  // No writer at all: the verb fails, and each expectation still says it was not measured.
  ProcessResult no_writer = RunProcess({kPlexus, "topic", "hz", "nosuch", "--domain", "71",
                                        "--timeout", "0.5", "--expect", "rate>=1"});
  EXPECT_EQ(no_writer.exit_code, 1);
  EXPECT_THAT(no_writer.err, AllOf(HasSubstr("no writer of topic \"nosuch\" appeared on domain 71"),
                                   HasSubstr("rate>=1: could not be measured, FAILED")));
}

TEST(TopicEcho, SaysWhatItWaitsForAndSuggestsTheNearestTopicForARosStyleName) {
  TemporaryDirectory output;
  ChildProcess host = RunExample("232", output);
  ASSERT_EQ(RunProcess({kPlexus, "topic", "info", "setpoint", "--domain", "232", "--timeout", "20",
                        "--expect", "writers>=1"})
                .exit_code,
            0);
  // After a second of silence it says what it waits for; at the end, the nearest topic.
  ProcessResult echo =
      RunProcess({kPlexus, "topic", "echo", "/setpoint", "--domain", "232", "--timeout", "5"});
  EXPECT_EQ(echo.exit_code, 1);
  EXPECT_THAT(
      echo.err,
      AllOf(HasSubstr("plexus: waiting for a writer on topic \"/setpoint\" (domain 232)..."),
            HasSubstr("plexus: no writer of topic \"/setpoint\" appeared on domain 232; did "
                      "you mean \"setpoint\"? topics seen: command, plant_output, ")));
  EXPECT_EQ(echo.out, "");
  // A typo, for the verbs that only look.
  ProcessResult info =
      RunProcess({kPlexus, "topic", "info", "setpiont", "--domain", "232", "--timeout", "4"});
  EXPECT_EQ(info.exit_code, 0) << info.err;
  EXPECT_EQ(info.out, "topic setpiont: 0 writers, 0 readers\n");
  EXPECT_THAT(info.err, HasSubstr("plexus: no endpoint of topic \"setpiont\" on domain 232; did "
                                  "you mean \"setpoint\"? topics seen: "));
  // A topic that has a reader but no writer is not suggested for itself.
  ChildProcess subscriber(
      {kPeer, "subscribe", "--domain", "232", "--topic", "readings", "--reliability", "reliable"});
  ProcessResult unwritten =
      RunProcess({kPlexus, "topic", "hz", "readings", "--domain", "232", "--timeout", "4"});
  EXPECT_EQ(unwritten.exit_code, 1);
  EXPECT_THAT(unwritten.err,
              HasSubstr("plexus: no writer of topic \"readings\" appeared on domain 232; topics "
                        "seen: "));
  EXPECT_THAT(unwritten.err, HasSubstr(", readings, "));
  // A writer that appears within the second: nothing to say.
  ProcessResult found = RunProcess(
      {kPlexus, "topic", "echo", "setpoint", "--once", "--domain", "232", "--timeout", "20"});
  EXPECT_EQ(found.exit_code, 0) << found.err;
}

TEST(TopicInfo, ExplainsWhyABestEffortWriterAndAReliableReaderDoNotMatch) {
  ChildProcess writer({kPeer, "publish", "--domain", "72", "--topic", "mismatch", "--rate", "10",
                       "--count", "1000000", "--reliability", "best_effort"});
  ChildProcess reader(
      {kPeer, "subscribe", "--domain", "72", "--topic", "mismatch", "--reliability", "reliable"});
  ProcessResult info =
      RunProcess({kPlexus, "topic", "info", "mismatch", "--domain", "72", "--timeout", "20",
                  "--expect", "writers>=1", "--expect", "readers>=1"});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_THAT(info.out,
              AllOf(HasSubstr("topic mismatch: 1 writer, 1 reader"), HasSubstr("NO MATCH"),
                    HasSubstr("offered BEST_EFFORT"), HasSubstr("requested RELIABLE"),
                    HasSubstr("the writer offers BEST_EFFORT but the reader requests "
                              "RELIABLE")));
  // Expecting the pair to match fails, with both ends seen.
  ProcessResult expect_match =
      RunProcess({kPlexus, "topic", "info", "mismatch", "--domain", "72", "--timeout", "8",
                  "--expect", "writers>=1", "--expect", "readers>=1", "--expect", "matched>=1"});
  EXPECT_EQ(expect_match.exit_code, 1);
  EXPECT_THAT(expect_match.err, AllOf(HasSubstr("writers>=1: measured 1, passed"),
                                      HasSubstr("readers>=1: measured 1, passed"),
                                      HasSubstr("matched>=1: measured 0, FAILED")));
}

TEST(TopicInfo, ShowsTheMatchedPairOfTwoHostsSharingATopic) {
  TemporaryDirectory output;
  ChildProcess reader({kPlexus, "run", kGraphs + "dds_reader.xml", "--domain", "68", "--duration",
                       "60", "--output-dir", output.str()});
  // Killed at the end of the test: its output directory is the test's, not the user's.
  ChildProcess writer({kPlexus, "run", kGraphs + "dds_writer.xml", "--domain", "68", "--duration",
                       "60", "--output-dir", output.str()});
  ProcessResult info =
      RunProcess({kPlexus, "topic", "info", "signal", "--domain", "68", "--timeout", "20",
                  "--expect", "writers>=1", "--expect", "readers>=1", "--expect", "matched>=1"});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_THAT(info.out, AllOf(HasSubstr("topic signal: 1 writer, 1 reader"),
                              HasSubstr("of plexus/dds_writer (pid "),
                              HasSubstr("of plexus/dds_reader (pid "), HasSubstr(": match\n")));
}

TEST(TopicPub, FeedsAGraphThatReadsTheTopic) {
  TemporaryDirectory output;
  ChildProcess host({kPlexus, "run", kGraphs + "dds_reader.xml", "--domain", "69", "--duration",
                     "60", "--output-dir", output.str()});
  ProcessResult pub = RunProcess({kPlexus, "topic", "pub", "signal", "plexus::msg::Scalar",
                                  "{value: 0.5}", "--rate", "50", "--times", "20", "--wait-readers",
                                  "1", "--domain", "69", "--timeout", "30"});
  ASSERT_EQ(pub.exit_code, 0) << pub.err;
  // The graph's gain (x10) ran on what was published. The pub ends once its samples are
  // acknowledged, which can be before the host has stepped on them (slowly, under TSan), and the
  // recorder flushes every 100 ms: wait for the row, then stop the host.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (testing::ReadFile(output / "scaled.csv").find(",5\n") == std::string::npos &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  host.Signal(SIGINT);
  ProcessResult ran = host.Wait(std::chrono::seconds(30));
  ASSERT_EQ(ran.exit_code, 0) << ran.err;
  EXPECT_THAT(testing::ReadFile(output / "scaled.csv"), HasSubstr(",5\n"));
}

TEST(TopicEcho, PrintsPlexusSamplesAsYamlJsonOrOneField) {
  TemporaryDirectory output;
  ChildProcess host = RunExample("73", output);
  ProcessResult yaml = RunProcess(
      {kPlexus, "topic", "echo", "setpoint", "-n", "3", "--domain", "73", "--timeout", "20"});
  ASSERT_EQ(yaml.exit_code, 0) << yaml.err;
  EXPECT_EQ(Count(yaml.out, "---\n"), 3u) << yaml.out;
  EXPECT_THAT(yaml.out, AllOf(HasSubstr("header:\n  stamp_ns: "), HasSubstr("\n  seq: "),
                              HasSubstr("\nvalue: ")));

  ProcessResult json = RunProcess({kPlexus, "topic", "echo", "setpoint", "--once", "--json",
                                   "--domain", "73", "--timeout", "20"});
  ASSERT_EQ(json.exit_code, 0) << json.err;
  EXPECT_THAT(json.out, AllOf(HasSubstr("{\"header\":{\"stamp_ns\":"), HasSubstr("\"value\":")));
  EXPECT_EQ(Count(json.out, "\n"), 1u);

  ProcessResult field = RunProcess({kPlexus, "topic", "echo", "setpoint", "--once", "--field",
                                    "header.seq", "--domain", "73", "--timeout", "20"});
  ASSERT_EQ(field.exit_code, 0) << field.err;
  EXPECT_THAT(field.out, ::testing::MatchesRegex("[0-9]+\n---\n"));

  // The host's diagnostics, a keyed topic (by host and component).
  ProcessResult diagnostics = RunProcess({kPlexus, "topic", "echo", "plexus/diagnostics", "-n", "4",
                                          "--domain", "73", "--timeout", "20"});
  ASSERT_EQ(diagnostics.exit_code, 0) << diagnostics.err;
  EXPECT_THAT(diagnostics.out,
              AllOf(HasSubstr("component_name: controller"), HasSubstr("component_type: std/Pid")));

  ProcessResult bad_field = RunProcess({kPlexus, "topic", "echo", "setpoint", "--once", "--field",
                                        "vlaue", "--domain", "73", "--timeout", "20"});
  EXPECT_EQ(bad_field.exit_code, 3);
  EXPECT_THAT(bad_field.err, HasSubstr("fields: header, value"));
}

TEST(TopicEcho, ReadsAHostsLogLinesIncludingThoseBeforeItJoined) {
  TemporaryDirectory output;
  // The lifecycle probes log every lifecycle call; the log topic keeps its last 100 lines for
  // readers that join late (TRANSIENT_LOCAL), as this one does.
  ChildProcess host({kPlexus, "run", kGraphs + "lifecycle.xml", "--plugin", kProbePlugin,
                     "--domain", "87", "--duration", "60", "--output-dir", output.str()});
  ASSERT_TRUE(host.WaitForStderr("lifecycle: activate", std::chrono::seconds(20)));
  ProcessResult log = RunProcess(
      {kPlexus, "topic", "echo", "plexus/log", "-n", "2", "--domain", "87", "--timeout", "20"});
  ASSERT_EQ(log.exit_code, 0) << log.err;
  EXPECT_THAT(log.out, AllOf(HasSubstr("severity: SEVERITY_INFO"),
                             HasSubstr("text: \"lifecycle: configure\"")));
}

TEST(TopicEcho, DecodesAForeignFastDdsTypeThroughTypeDiscovery) {
  ChildProcess peer({kPeer, "publish", "--domain", "74", "--topic", "readings", "--rate", "20",
                     "--count", "1000000"});
  ProcessResult echo = RunProcess(
      {kPlexus, "topic", "echo", "readings", "-n", "2", "--domain", "74", "--timeout", "20"});
  ASSERT_EQ(echo.exit_code, 0) << echo.err;
  EXPECT_THAT(echo.out, AllOf(HasSubstr("value: "), HasSubstr("label: reading-")));
}

TEST(TopicEcho, SaysWhyATypeWithoutTypeObjectsCannotBeDecoded) {
  ChildProcess peer({kPeer, "publish", "--domain", "75", "--topic", "opaque", "--rate", "20",
                     "--count", "1000000", "--no-type-object"});
  ProcessResult echo = RunProcess(
      {kPlexus, "topic", "echo", "opaque", "--once", "--domain", "75", "--timeout", "20"});
  EXPECT_EQ(echo.exit_code, 1);
  EXPECT_THAT(echo.err, AllOf(HasSubstr("cannot decode topic \"opaque\""),
                              HasSubstr("is not a Plexus type, no --idl file defines it"),
                              HasSubstr("hz`, `bw` and `record` work without the type")));
  // The same samples decode with the IDL given by hand.
  ProcessResult with_idl = RunProcess({kPlexus, "topic", "echo", "opaque", "--once", "--idl",
                                       PLEXUS_DDS_PEER_IDL, "--domain", "75", "--timeout", "20"});
  ASSERT_EQ(with_idl.exit_code, 0) << with_idl.err;
  EXPECT_THAT(with_idl.out, HasSubstr("label: reading-"));
}

TEST(TopicEcho, SaysWhenAWritersQosDoesNotMatchWhatItWasToldToRead) {
  ChildProcess writer({kPeer, "publish", "--domain", "94", "--topic", "lossy", "--rate", "20",
                       "--count", "1000000", "--reliability", "best_effort"});
  // --idl: the type is at hand at once, so the run is about QoS, not type discovery.
  ProcessResult echo =
      RunProcess({kPlexus, "topic", "echo", "lossy", "--once", "--reliability", "reliable", "--idl",
                  PLEXUS_DDS_PEER_IDL, "--domain", "94", "--timeout", "8"});
  EXPECT_EQ(echo.exit_code, 1);
  EXPECT_THAT(echo.err, AllOf(HasSubstr("a writer of \"lossy\" offers QoS this reader does not "
                                        "match (RELIABILITY)"),
                              HasSubstr("received 0 of 1 samples")));
  // Asking for what the writer offers reads it.
  ProcessResult matched = RunProcess({kPlexus, "topic", "echo", "lossy", "--once", "--reliability",
                                      "best_effort", "--domain", "94", "--timeout", "20"});
  EXPECT_EQ(matched.exit_code, 0) << matched.err;
}

TEST(TopicHz, MeasuresAPlainFastDdsPublisherWithoutItsType) {
  ChildProcess peer({kPeer, "publish", "--domain", "76", "--topic", "opaque", "--rate", "50",
                     "--count", "1000000", "--no-type-object"});
  // The rate is 1 / the mean interval between the samples received, i.e. (n - 1) over the span
  // from the first to the last; the peer publishes on an absolute schedule (a late sample is
  // followed by the ones due meanwhile), so a loaded machine moves only the ends of that span, by
  // a few percent of 3 s. +-25 % of 50 Hz leaves room for that and fails a rate off by 1.5 or 2.
  ProcessResult hz = RunProcess({kPlexus, "topic", "hz", "opaque", "--duration", "3", "--domain",
                                 "76", "--timeout", "30", "--expect", "rate>=37.5", "--expect",
                                 "rate<=62.5", "--expect", "samples>=50"});
  EXPECT_EQ(hz.exit_code, 0) << hz.out << hz.err;
  EXPECT_THAT(hz.out, AllOf(HasSubstr("average rate: "), HasSubstr("std dev")));
  ProcessResult bw = RunProcess({kPlexus, "topic", "bw", "opaque", "--duration", "2", "--domain",
                                 "76", "--timeout", "30", "--expect", "size_min>=32"});
  EXPECT_EQ(bw.exit_code, 0) << bw.out << bw.err;
  // Too high a bar fails, with exit code 1.
  ProcessResult too_fast =
      RunProcess({kPlexus, "topic", "hz", "opaque", "--duration", "1.5", "--domain", "76",
                  "--timeout", "30", "--expect", "rate>=500"});
  EXPECT_EQ(too_fast.exit_code, 1);
  EXPECT_THAT(too_fast.err, HasSubstr("rate>=500: measured"));
}

TEST(TopicDelay, MeasuresFromTheHeaderStampOfAHost) {
  TemporaryDirectory output;
  ChildProcess host = RunExample("77", output);
  // The host's 100 Hz setpoint, plexus::msg::Scalar: 4 bytes of encapsulation and 3 x 8 of data.
  // The host's executor keeps an absolute schedule and skips only activations more than a period
  // late, so load costs the rate a few percent at most: +-25 % fails a rate off by 1.5 or 2.
  ProcessResult hz =
      RunProcess({kPlexus, "topic", "hz", "setpoint", "--duration", "2", "--domain", "77",
                  "--timeout", "30", "--expect", "rate>=75", "--expect", "rate<=125"});
  EXPECT_EQ(hz.exit_code, 0) << hz.out << hz.err;
  ProcessResult bw =
      RunProcess({kPlexus, "topic", "bw", "setpoint", "--duration", "1", "--domain", "77",
                  "--timeout", "30", "--expect", "size_min==28", "--expect", "size_max==28"});
  EXPECT_EQ(bw.exit_code, 0) << bw.out << bw.err;
  ProcessResult delay =
      RunProcess({kPlexus, "topic", "delay", "setpoint", "--duration", "2", "--domain", "77",
                  "--timeout", "30", "--expect", "samples>=50", "--expect", "delay_max<2"});
  EXPECT_EQ(delay.exit_code, 0) << delay.out << delay.err;
  EXPECT_THAT(delay.out, HasSubstr("average delay: "));
}

TEST(TopicPub, PublishesYamlValuesThatEchoReads) {
  ChildProcess echo(
      {kPlexus, "topic", "echo", "commanded", "--once", "--domain", "78", "--timeout", "30"});
  ProcessResult pub = RunProcess({kPlexus, "topic", "pub", "commanded", "plexus::msg::Scalar",
                                  "{value: 2.5}", "--rate", "20", "--times", "40", "--domain", "78",
                                  "--timeout", "30", "--expect", "readers>=1"});
  ProcessResult echoed = echo.Wait(std::chrono::seconds(30));
  EXPECT_EQ(pub.exit_code, 0) << pub.err;
  ASSERT_EQ(echoed.exit_code, 0) << echoed.err;
  EXPECT_THAT(echoed.out, HasSubstr("value: 2.5"));
  // header.seq was filled in (left 0 in the values).
  EXPECT_THAT(echoed.out, Not(HasSubstr("seq: 0\n")));

  ProcessResult bad_value = RunProcess({kPlexus, "topic", "pub", "commanded", "plexus::msg::Scalar",
                                        "{vlaue: 2.5}", "--once", "--domain", "78"});
  EXPECT_EQ(bad_value.exit_code, 3);
  EXPECT_THAT(bad_value.err, HasSubstr("no field \"vlaue\" in plexus::msg::Scalar"));
  ProcessResult bad_type =
      RunProcess({kPlexus, "topic", "pub", "commanded", "plexus::msg::Scalr", "{}", "--once"});
  EXPECT_EQ(bad_type.exit_code, 3);
  EXPECT_THAT(bad_type.err, HasSubstr("unknown type plexus::msg::Scalr"));
}

TEST(TopicPub, AWriterFastDdsRefusesIsADdsErrorWithExitCodeTwo) {
  // Fast DDS 2.9 has no persistence service configured: a PERSISTENT writer cannot be made.
  ProcessResult refused =
      RunProcess({kPlexus, "topic", "pub", "kept", "plexus::msg::Scalar", "{value: 1}",
                  "--durability", "persistent", "--once", "--domain", "89", "--timeout", "5"});
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_THAT(refused.err, HasSubstr("plexus: Fast DDS could not create a writer for \"kept\" "
                                     "(type plexus::msg::Scalar)"));
}

TEST(TopicList, StatisticsTopicsAppearWhenAHostRunsWithStatistics) {
  TemporaryDirectory output;
  ChildProcess host({kPlexus, "run", kExample, "--domain", "79", "--duration", "60", "--statistics",
                     "--output-dir", output.str()});
  ProcessResult info =
      RunProcess({kPlexus, "topic", "info", "_fastdds_statistics_publication_throughput",
                  "--domain", "79", "--timeout", "20", "--expect", "writers>=1"});
  EXPECT_EQ(info.exit_code, 0) << info.out << info.err;
  EXPECT_THAT(info.out, HasSubstr("eprosima::fastdds::statistics::"));
}

}  // namespace
}  // namespace plexus
