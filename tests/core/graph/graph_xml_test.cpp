#include "graph/graph_xml.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace plexus::graph {
namespace {

namespace fs = std::filesystem;

using ::testing::AllOf;
using ::testing::Contains;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::Not;
using ::testing::SizeIs;

const std::string kFixtures = std::string(PLEXUS_TEST_DATA_DIR) + "/fixtures";

std::vector<std::string> Messages(const LoadedGraph& loaded) {
  std::vector<std::string> messages;
  for (const Diagnostic& error : loaded.errors) messages.push_back(error.ToString());
  return messages;
}

// Loads a graph given as text, as if from "graph.xml" in the working directory.
std::vector<std::string> Errors(const std::string& text) {
  return Messages(LoadGraphText(text, "graph.xml"));
}

// A fresh directory under the system's temporary directory, removed at the end of the test: the
// include tests write files, and never into the source tree.
class TempDir {
 public:
  TempDir() {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() / ("plexus_graph_xml_test_" + std::to_string(::getpid()) +
                                         "_" + test->test_suite_name() + "_" + test->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  // Writes `text` to `relative` (creating directories) and returns its full path.
  std::string Write(const std::string& relative, const std::string& text) const {
    const fs::path file = path_ / relative;
    fs::create_directories(file.parent_path());
    std::ofstream(file) << text;
    return file.string();
  }
  std::string Path(const std::string& relative) const { return (path_ / relative).string(); }

 private:
  fs::path path_;
};

TEST(SourceLocationTest, FormatsFileAndLine) {
  EXPECT_EQ((SourceLocation{"a.xml", 12}).ToString(), "a.xml:12");
  EXPECT_EQ((SourceLocation{"command line", 0}).ToString(), "command line");
  EXPECT_EQ((Diagnostic{{"a.xml", 3}, "something is wrong"}).ToString(),
            "a.xml:3: error: something is wrong");
}

TEST(LoadGraphFileTest, ReadsEveryElementOfTheFixture) {
  const std::string top = kFixtures + "/closed_loop.xml";
  const std::string fragment = kFixtures + "/fragments/plant.xml";
  const LoadedGraph loaded = LoadGraphFile(top);
  ASSERT_THAT(Messages(loaded), IsEmpty());
  const GraphSpec& graph = loaded.graph;
  EXPECT_EQ(graph.name, "closed_loop");
  EXPECT_EQ(graph.file, top);
  EXPECT_EQ(graph.domain_id, 42);
  EXPECT_EQ(graph.seed, 7u);
  EXPECT_EQ(graph.executor.priority, 80);
  EXPECT_THAT(graph.executor.cpus, ElementsAre(0, 1));
  EXPECT_EQ(graph.executor.where.ToString(), top + ":5");

  ASSERT_THAT(graph.topics, SizeIs(3));
  EXPECT_EQ(graph.topics[0].name, "command");
  EXPECT_EQ(graph.topics[0].qos.reliability, Reliability::kReliable);
  EXPECT_EQ(graph.topics[0].qos.depth, 1);
  EXPECT_EQ(graph.topics[0].qos.deadline_ns, 20'000'000);
  EXPECT_TRUE(graph.topics[0].exported);
  EXPECT_EQ(graph.topics[1].name, "plant_output");
  EXPECT_EQ(graph.topics[1].qos.reliability, Reliability::kBestEffort);
  EXPECT_EQ(graph.topics[1].qos.depth, 4);
  EXPECT_EQ(graph.topics[1].qos.deadline_ns, 0);
  // Included topics and components join the graph where the <include> stands.
  EXPECT_EQ(graph.topics[2].name, "plant_output_delayed");
  EXPECT_FALSE(graph.topics[2].exported);
  EXPECT_EQ(graph.topics[2].where.ToString(), fragment + ":4");

  ASSERT_THAT(graph.components, SizeIs(4));
  const ComponentSpec& plant = graph.components[0];
  EXPECT_EQ(plant.name, "plant");
  EXPECT_EQ(plant.type, "test/Plant");
  EXPECT_EQ(plant.where.ToString(), fragment + ":5");
  EXPECT_FALSE(plant.rate_hz.has_value());
  // The fragment's own value first, then the including file's <set>: the last one wins.
  ASSERT_THAT(plant.parameters, SizeIs(2));
  EXPECT_EQ(plant.parameters[0].value, "1.0");
  EXPECT_EQ(plant.parameters[0].where.ToString(), fragment + ":6");
  EXPECT_EQ(plant.parameters[1].name, "gain");
  EXPECT_EQ(plant.parameters[1].value, "2.0");
  EXPECT_EQ(plant.parameters[1].where.ToString(), top + ":9");
  ASSERT_THAT(plant.bindings, SizeIs(2));
  EXPECT_EQ(plant.bindings[0].port, "u");
  EXPECT_EQ(plant.bindings[0].topic, "command");
  EXPECT_EQ(plant.bindings[0].direction, PortDirection::kInput);
  EXPECT_EQ(plant.bindings[1].direction, PortDirection::kOutput);
  EXPECT_EQ(graph.components[1].name, "delay");
  EXPECT_EQ(graph.components[2].name, "reference");
  EXPECT_EQ(graph.components[2].rate_hz, 50.0);

  const ComponentSpec& pid = graph.components[3];
  EXPECT_EQ(pid.name, "pid");
  EXPECT_EQ(pid.rate_hz, 100.0);
  ASSERT_THAT(pid.parameters, SizeIs(2));
  EXPECT_EQ(pid.parameters[0].name, "kp");
  EXPECT_EQ(pid.parameters[0].value, "2.0");
  // <param name="ki">0.5</param>: the value may be the element's text.
  EXPECT_EQ(pid.parameters[1].name, "ki");
  EXPECT_EQ(pid.parameters[1].value, "0.5");
  EXPECT_EQ(pid.parameters[1].where.ToString(), top + ":17");
  ASSERT_THAT(pid.bindings, SizeIs(3));
  EXPECT_EQ(pid.bindings[2].port, "command");
  EXPECT_EQ(pid.bindings[2].where.ToString(), top + ":20");
}

TEST(LoadGraphTextTest, DefaultsApplyWhenAttributesAreLeftOut) {
  const LoadedGraph loaded = LoadGraphText(R"(<graph>
  <topic name="t"/>
  <component name="c" type="test/Source"/>
</graph>)",
                                           "graph.xml");
  ASSERT_THAT(Messages(loaded), IsEmpty());
  EXPECT_EQ(loaded.graph.name, "");
  EXPECT_FALSE(loaded.graph.domain_id.has_value());
  EXPECT_FALSE(loaded.graph.seed.has_value());
  EXPECT_EQ(loaded.graph.executor.priority, 0);
  EXPECT_THAT(loaded.graph.executor.cpus, IsEmpty());
  const TopicSpec& topic = loaded.graph.topics.at(0);
  EXPECT_EQ(topic.qos.reliability, Reliability::kReliable);
  EXPECT_EQ(topic.qos.depth, 1);
  EXPECT_EQ(topic.qos.deadline_ns, 0);
  EXPECT_TRUE(topic.exported);
  EXPECT_FALSE(loaded.graph.components.at(0).rate_hz.has_value());
  EXPECT_EQ(loaded.graph.where.ToString(), "graph.xml:1");
}

TEST(LoadGraphTextTest, ReportsUnknownAttributesWithTheValidOnes) {
  EXPECT_THAT(
      Errors(R"(<graph name="g">
  <component name="pid" type="std/Pid" rat="100"/>
</graph>)"),
      ElementsAre(
          "graph.xml:2: error: unknown attribute \"rat\" on <component>; did you "
          "mean \"rate\"? valid attributes: name, type, rate, budget_ms, watchdog_ms, host"));
  EXPECT_THAT(
      Errors(R"(<graph nmae="g" colour="red">
  <topic name="t" qos="fast"/>
  <executor priority="1" affinity="0"/>
  <include file="x.xml" optional="true"/>
  <component name="c" type="t">
    <param name="p" value="1" unit="m"/>
    <input port="i" topic="t" queue="3"/>
  </component>
</graph>)"),
      ElementsAre("graph.xml:1: error: unknown attribute \"nmae\" on <graph>; did you mean "
                  "\"name\"? valid attributes: name, domain, seed, enclave",
                  "graph.xml:1: error: unknown attribute \"colour\" on <graph>; valid attributes: "
                  "name, domain, seed, enclave",
                  "graph.xml:2: error: unknown attribute \"qos\" on <topic>; valid attributes: "
                  "name, reliability, depth, deadline_ms, liveliness_ms, export",
                  "graph.xml:3: error: unknown attribute \"affinity\" on <executor>; valid "
                  "attributes: priority, cpus, on_fault",
                  "graph.xml:4: error: unknown attribute \"optional\" on <include>; valid "
                  "attributes: file, host",
                  HasSubstr("graph.xml:4: error: cannot read included file \"x.xml\" (x.xml): "),
                  "graph.xml:6: error: unknown attribute \"unit\" on <param>; valid attributes: "
                  "name, value",
                  "graph.xml:7: error: unknown attribute \"queue\" on <input>; valid attributes: "
                  "port, topic"));
}

TEST(LoadGraphTextTest, ReadsTheEnclaveAndNamesABadOne) {
  const LoadedGraph loaded =
      LoadGraphText(R"(<graph name="g" enclave="/robot/drivers"/>)", "g.xml");
  EXPECT_THAT(Messages(loaded), IsEmpty());
  EXPECT_EQ(loaded.graph.enclave, "/robot/drivers");
  EXPECT_EQ(loaded.graph.enclave_where.ToString(), "g.xml:1");
  EXPECT_THAT(Errors(R"(<graph name="g" enclave="robot/drivers"/>)"),
              ElementsAre("graph.xml:1: error: attribute enclave of <graph>: enclave "
                          "\"robot/drivers\" is no enclave name: a path such as \"/robot/drivers\" "
                          "(\"/\" then letters, digits, '_' or '-', per segment)"));
}

TEST(LoadGraphTextTest, ReportsUnknownElementsWithTheValidOnes) {
  EXPECT_THAT(
      Errors(R"(<graph>
  <compnent name="a" type="t"/>
  <component name="b" type="t">
    <parameter name="x" value="1"/>
    <input port="i" topic="t"><extra/></input>
  </component>
  <include file="missing.xml"><override param="a.b" value="1"/></include>
  <topic name="t"><qos/></topic>
</graph>)"),
      ElementsAre("graph.xml:2: error: unknown element <compnent> in <graph>; did you "
                  "mean <component>? valid elements: executor, host, topic, include, component, "
                  "discovery",
                  "graph.xml:4: error: unknown element <parameter> in <component>; "
                  "valid elements: param, input, output",
                  "graph.xml:5: error: unknown element <extra> in <input>; <input> has "
                  "no child elements",
                  "graph.xml:7: error: unknown element <override> in <include>; valid "
                  "elements: set",
                  HasSubstr("graph.xml:7: error: cannot read included file"),
                  "graph.xml:8: error: unknown element <qos> in <topic>; <topic> has no "
                  "child elements"));
}

TEST(LoadGraphTextTest, ReportsMissingAndEmptyRequiredAttributes) {
  EXPECT_THAT(Errors(R"(<graph>
  <component type="t">
    <param value="1"/>
    <input topic="x"/>
    <output port="o"/>
  </component>
  <component name="" type="t"/>
  <topic/>
  <include/>
  <include file="  "/>
</graph>)"),
              ElementsAre("graph.xml:2: error: <component> is missing required attribute \"name\"",
                          "graph.xml:3: error: <param> is missing required attribute \"name\"",
                          "graph.xml:4: error: <input> is missing required attribute \"port\"",
                          "graph.xml:5: error: <output> is missing required attribute \"topic\"",
                          "graph.xml:7: error: attribute name of <component> is empty",
                          "graph.xml:8: error: <topic> is missing required attribute \"name\"",
                          "graph.xml:9: error: <include> is missing required attribute \"file\"",
                          "graph.xml:10: error: attribute file of <include> is empty"));
}

TEST(LoadGraphTextTest, ReportsParamValuesGivenTwiceOrNotAtAll) {
  EXPECT_THAT(Errors(R"(<graph>
  <component name="c" type="t">
    <param name="a" value="1">2</param>
    <param name="b"/>
    <param name="c">   </param>
    <param name="d" value=""/>
    <param name="e"><!-- a comment is not a value -->7</param>
  </component>
</graph>)"),
              ElementsAre("graph.xml:3: error: <param name=\"a\"> has both a value attribute and "
                          "text; give the value once",
                          "graph.xml:4: error: <param name=\"b\"> has no value; write "
                          "value=\"...\" or put the value between the tags",
                          "graph.xml:5: error: <param name=\"c\"> has no value; write "
                          "value=\"...\" or put the value between the tags"));
  const LoadedGraph loaded = LoadGraphText(R"(<graph><component name="c" type="t">
    <param name="d" value=""/><param name="e"><!-- c -->7</param></component></graph>)",
                                           "g.xml");
  ASSERT_THAT(Messages(loaded), IsEmpty());
  EXPECT_EQ(loaded.graph.components[0].parameters[0].value, "");
  EXPECT_EQ(loaded.graph.components[0].parameters[1].value, "7");
}

TEST(LoadGraphTextTest, ReportsBadNumbersAtTheirAttribute) {
  EXPECT_THAT(
      Errors(R"(<graph domain="300" seed="-1">
  <executor priority="120" cpus="0, x"/>
  <topic name="a" depth="0" deadline_ms="-5" reliability="fast" export="maybe"/>
  <topic name="b" depth="1.5" deadline_ms="soon"/>
  <component name="c" type="t" rate="-10"/>
  <component name="d" type="t" rate="0"/>
  <component name="e" type="t" rate="fast"/>
  <component name="f" type="t" rate="3e9"/>
  <component name="g" type="t" rate="1e12"/>
  <component name="h" type="t" rate="1e-10"/>
  <component name="i" type="t" rate="1000001"/>
</graph>)"),
      ElementsAre(
          "graph.xml:1: error: attribute domain of <graph>: domain 300 is out of range [0, 232]",
          "graph.xml:1: error: attribute seed of <graph>: value \"-1\" is not an unsigned "
          "integer (0 to 18446744073709551615)",
          "graph.xml:2: error: attribute priority of <executor>: priority 120 is out of range "
          "[0, 99] (SCHED_FIFO 1..99; 0: normal scheduling)",
          "graph.xml:2: error: attribute cpus of <executor>: element 2 of integer[] \"0, x\": "
          "value \"x\" is not an integer",
          "graph.xml:3: error: attribute reliability of <topic>: value \"fast\" is not one of: "
          "reliable, best_effort",
          "graph.xml:3: error: attribute depth of <topic>: depth 0 is out of range [1, "
          "2147483647]",
          "graph.xml:3: error: attribute deadline_ms of <topic>: deadline -5 ms is negative (0 "
          "means no deadline)",
          "graph.xml:3: error: attribute export of <topic>: value \"maybe\" is not a bool; "
          "valid: true, false, yes, no, on, off, 1, 0",
          "graph.xml:4: error: attribute depth of <topic>: value \"1.5\" is not an integer",
          "graph.xml:4: error: attribute deadline_ms of <topic>: value \"soon\" is not a real "
          "number",
          "graph.xml:5: error: attribute rate of <component>: rate -10 Hz is out of range [1e-06, "
          "1e+06] Hz (a period from 1 us to 11.6 days)",
          "graph.xml:6: error: attribute rate of <component>: rate 0 Hz is out of range [1e-06, "
          "1e+06] Hz (a period from 1 us to 11.6 days)",
          "graph.xml:7: error: attribute rate of <component>: value \"fast\" is not a real "
          "number",
          // A period that rounds to 0 ns would make the component input-triggered, one that
          // overflows int64 nanoseconds would make it never run.
          "graph.xml:8: error: attribute rate of <component>: rate 3e+09 Hz is out of range "
          "[1e-06, 1e+06] Hz (a period from 1 us to 11.6 days)",
          "graph.xml:9: error: attribute rate of <component>: rate 1e+12 Hz is out of range "
          "[1e-06, 1e+06] Hz (a period from 1 us to 11.6 days)",
          "graph.xml:10: error: attribute rate of <component>: rate 1e-10 Hz is out of range "
          "[1e-06, 1e+06] Hz (a period from 1 us to 11.6 days)",
          "graph.xml:11: error: attribute rate of <component>: rate 1000001 Hz is out of range "
          "[1e-06, 1e+06] Hz (a period from 1 us to 11.6 days)"));
  EXPECT_THAT(Errors(R"(<graph><component name="c" type="t" rate="inf"/></graph>)"),
              ElementsAre("graph.xml:1: error: attribute rate of <component>: value \"inf\" is "
                          "not a finite real number"));
  EXPECT_THAT(Errors(R"(<graph domain="-1" seed="18446744073709551616">
  <executor cpus="-2"/><topic name="t" deadline_ms="1e300" depth="99999999999"/></graph>)"),
              ElementsAre(HasSubstr("domain -1 is out of range [0, 232]"),
                          HasSubstr("value \"18446744073709551616\" is not an unsigned integer"),
                          HasSubstr("CPU -2 is not a CPU number (>= 0)"),
                          HasSubstr("depth 99999999999 is out of range [1, 2147483647]"),
                          HasSubstr("deadline 1e+300 ms is out of range")));
  EXPECT_THAT(Errors(R"(<graph><topic name="t" deadline_ms="-1e300"/></graph>)"),
              ElementsAre(HasSubstr("deadline -1e+300 ms is out of range")));
}

TEST(LoadGraphTextTest, AcceptsTheLimitsOfEveryNumber) {
  const LoadedGraph loaded = LoadGraphText(R"(<graph domain="232" seed="18446744073709551615">
  <executor priority="99" cpus="3 5"/>
  <topic name="t" depth="2147483647" deadline_ms="0.5" export="false"/>
  <component name="c" type="t" rate="1e-6"/>
  <component name="d" type="t" rate="1e6"/>
</graph>)",
                                           "graph.xml");
  ASSERT_THAT(Messages(loaded), IsEmpty());
  EXPECT_EQ(loaded.graph.domain_id, 232);
  EXPECT_EQ(loaded.graph.seed, 18446744073709551615u);
  EXPECT_EQ(loaded.graph.executor.priority, 99);
  EXPECT_THAT(loaded.graph.executor.cpus, ElementsAre(3, 5));
  EXPECT_EQ(loaded.graph.topics[0].qos.depth, 2147483647);
  EXPECT_EQ(loaded.graph.topics[0].qos.deadline_ns, 500'000);
  EXPECT_FALSE(loaded.graph.topics[0].exported);
  EXPECT_EQ(loaded.graph.components[0].rate_hz, 1e-6);
  EXPECT_EQ(loaded.graph.components[1].rate_hz, 1e6);
}

TEST(LoadGraphTextTest, ReportsDuplicateComponentsAndTopicsWithBothLocations) {
  const LoadedGraph loaded = LoadGraphText(R"(<graph>
  <topic name="t"/>
  <component name="pid" type="a"/>
  <component name="pid" type="b"/>
  <topic name="t" depth="2"/>
</graph>)",
                                           "graph.xml");
  EXPECT_THAT(Messages(loaded),
              ElementsAre("graph.xml:4: error: duplicate component \"pid\"; first defined at "
                          "graph.xml:3",
                          "graph.xml:5: error: topic \"t\" is declared twice; first at "
                          "graph.xml:2"));
  // The first definition stays; the duplicate is dropped so that nothing reports it again.
  ASSERT_THAT(loaded.graph.components, SizeIs(1));
  EXPECT_EQ(loaded.graph.components[0].type, "a");
  ASSERT_THAT(loaded.graph.topics, SizeIs(1));
  EXPECT_EQ(loaded.graph.topics[0].qos.depth, 1);
}

TEST(LoadGraphTextTest, OnlyTheTopLevelFileSetsDomainSeedAndExecutor) {
  const TempDir dir;
  dir.Write("part.xml", R"(<graph name="part" domain="3" seed="4">
  <executor priority="10"/>
  <component name="x" type="t"/>
</graph>)");
  const std::string top = dir.Write("top.xml", R"(<graph domain="1">
  <executor priority="5"/>
  <executor priority="6"/>
  <include file="part.xml"/>
</graph>)");
  const std::string part = dir.Path("part.xml");
  const LoadedGraph loaded = LoadGraphFile(top);
  EXPECT_THAT(Messages(loaded),
              ElementsAre(top + ":3: error: second <executor>; the first is at " + top + ":2",
                          part + ":1: error: only the top-level graph file may set domain; " +
                              part + " is included",
                          part + ":1: error: only the top-level graph file may set seed; " + part +
                              " is included",
                          part +
                              ":2: error: only the top-level graph file may have an "
                              "<executor>; " +
                              part + " is included"));
  EXPECT_EQ(loaded.graph.domain_id, 1);
  EXPECT_EQ(loaded.graph.executor.priority, 5);
  // The included file's name does not rename the graph.
  EXPECT_EQ(loaded.graph.name, "");
  EXPECT_THAT(loaded.graph.components, SizeIs(1));
}

TEST(LoadGraphTextTest, ReadsDiscoveryModesTheirListsAndTheLease) {
  const LoadedGraph server = LoadGraphText(R"(<graph>
  <discovery mode="server" servers=";10.0.0.2:11900, 10.0.0.3" lease_ms="1000"/>
</graph>)",
                                           "graph.xml");
  EXPECT_THAT(Messages(server), IsEmpty());
  EXPECT_EQ(server.graph.discovery.mode, internal::DiscoveryMode::kServer);
  // The first id skipped, the default port filled in.
  EXPECT_THAT(server.graph.discovery.servers, ElementsAre("", "10.0.0.2:11900", "10.0.0.3:11811"));
  EXPECT_EQ(server.graph.discovery.lease_ns, 1'000'000'000);
  const LoadedGraph peers = LoadGraphText(R"(<graph>
  <discovery mode="static" peers="10.0.0.2;10.0.0.3"/>
</graph>)",
                                          "graph.xml");
  EXPECT_THAT(Messages(peers), IsEmpty());
  EXPECT_EQ(peers.graph.discovery.mode, internal::DiscoveryMode::kStatic);
  EXPECT_THAT(peers.graph.discovery.peers, ElementsAre("10.0.0.2", "10.0.0.3"));
  // Without <discovery>: simple, Fast DDS' lease.
  const LoadedGraph simple = LoadGraphText("<graph/>", "graph.xml");
  EXPECT_EQ(simple.graph.discovery.mode, internal::DiscoveryMode::kSimple);
  EXPECT_EQ(simple.graph.discovery.lease_ns, 0);
}

TEST(LoadGraphTextTest, ReportsBadDiscoveryAtItsAttribute) {
  EXPECT_THAT(Errors(R"(<graph>
  <discovery mode="multicast"/>
</graph>)"),
              ElementsAre("graph.xml:2: error: attribute mode of <discovery>: value \"multicast\" "
                          "is not one of: simple, server, static"));
  EXPECT_THAT(Errors(R"(<graph>
  <discovery mode="server"
             peers="10.0.0.2"/>
</graph>)"),
              ElementsAre("graph.xml:2: error: <discovery mode=\"server\"> needs servers",
                          "graph.xml:3: error: attribute peers of <discovery>: only for "
                          "mode=\"static\""));
  EXPECT_THAT(Errors(R"(<graph>
  <discovery mode="server" servers="10.0.0.1:0;robot:11811" lease_ms="5"/>
</graph>)"),
              ElementsAre("graph.xml:2: error: attribute servers of <discovery>: server "
                          "\"10.0.0.1:0\": the port is not an integer in [1, 65535]",
                          "graph.xml:2: error: attribute lease_ms of <discovery>: participant "
                          "lease 5 ms is not between 10 ms and an hour"));
  EXPECT_THAT(Errors(R"(<graph>
  <discovery mode="static" peers=" ; "/>
  <discovery/>
</graph>)"),
              ElementsAre("graph.xml:2: error: attribute peers of <discovery>: no peer: give at "
                          "least one IPv4 address",
                          "graph.xml:3: error: second <discovery>; the first is at graph.xml:2"));
}

TEST(LoadGraphFileTest, ResolvesNestedIncludesRelativeToTheIncludingFile) {
  const TempDir dir;
  dir.Write("chains/leaf.xml", R"(<graph><component name="leaf" type="t"/></graph>)");
  dir.Write("chains/middle.xml", R"(<graph>
  <component name="middle" type="t"/>
  <include file="leaf.xml"/>
</graph>)");
  const std::string top = dir.Write("robot/top.xml", R"(<graph name="robot">
  <component name="first" type="t"/>
  <include file="../chains/middle.xml">
    <set param="leaf.gain" value="3"/>
    <set param="middle.mode" value="fast"/>
  </include>
  <component name="last" type="t"/>
</graph>)");
  const LoadedGraph loaded = LoadGraphFile(top);
  ASSERT_THAT(Messages(loaded), IsEmpty());
  std::vector<std::string> names;
  for (const auto& component : loaded.graph.components) names.push_back(component.name);
  EXPECT_THAT(names, ElementsAre("first", "middle", "leaf", "last"));
  const ComponentSpec& leaf = loaded.graph.components[2];
  EXPECT_EQ(leaf.where.ToString(), dir.Path("chains/leaf.xml") + ":1");
  ASSERT_THAT(leaf.parameters, SizeIs(1));
  EXPECT_EQ(leaf.parameters[0].name, "gain");
  EXPECT_EQ(leaf.parameters[0].value, "3");
  EXPECT_EQ(leaf.parameters[0].where.ToString(), top + ":4");
}

TEST(LoadGraphFileTest, ReportsARecursiveIncludeWithItsChain) {
  const TempDir dir;
  const std::string a = dir.Write("a.xml", R"(<graph>
  <include file="sub/b.xml"/>
</graph>)");
  const std::string b = dir.Write("sub/b.xml", R"(<graph>
  <component name="in_b" type="t"/>
  <include file="../a.xml"/>
</graph>)");
  const LoadedGraph loaded = LoadGraphFile(a);
  EXPECT_THAT(Messages(loaded), ElementsAre(b + ":3: error: recursive include of \"../a.xml\": " +
                                            a + " -> " + b + " -> " + a));
  EXPECT_THAT(loaded.graph.components, SizeIs(1));

  const std::string self = dir.Write("self.xml", R"(<graph><include file="self.xml"/></graph>)");
  EXPECT_THAT(
      Messages(LoadGraphFile(self)),
      ElementsAre(self + ":1: error: recursive include of \"self.xml\": " + self + " -> " + self));
}

TEST(LoadGraphFileTest, IncludingOneFileTwiceNamesBothIncludes) {
  const TempDir dir;
  const std::string part = dir.Write("part.xml", R"(<graph>
  <topic name="t"/>
  <component name="x" type="t"/>
</graph>)");
  dir.Write("middle.xml", R"(<graph>

  <include file="part.xml"/>
</graph>)");
  const std::string top = dir.Write("top.xml", R"(<graph>
  <include file="part.xml"/>
  <include file="./part.xml"/>
  <include file="middle.xml"/>
</graph>)");
  const std::string middle = dir.Path("middle.xml");
  // The fragment's lines are the same each time; the includes tell the definitions apart.
  EXPECT_THAT(
      Messages(LoadGraphFile(top)),
      ElementsAre(part + ":2: error: topic \"t\" (included at " + top +
                      ":3) is declared twice; first at " + part + ":2 (included at " + top + ":2)",
                  part + ":3: error: duplicate component \"x\" (included at " + top +
                      ":3); first defined at " + part + ":3 (included at " + top + ":2)",
                  part + ":2: error: topic \"t\" (included at " + top + ":4 -> " + middle +
                      ":3) is declared twice; first at " + part + ":2 (included at " + top + ":2)",
                  part + ":3: error: duplicate component \"x\" (included at " + top + ":4 -> " +
                      middle + ":3); first defined at " + part + ":3 (included at " + top + ":2)"));
  // A name the top-level file defines itself has no include to name.
  const std::string own = dir.Write("own.xml", R"(<graph>
  <component name="x" type="t"/>
  <include file="part.xml"/>
</graph>)");
  EXPECT_THAT(Messages(LoadGraphFile(own)),
              ElementsAre(part + ":3: error: duplicate component \"x\" (included at " + own +
                          ":3); first defined at " + own + ":2"));
}

TEST(LoadGraphFileTest, ReportsUnreadableFiles) {
  const TempDir dir;
  const std::string missing = dir.Path("nothing.xml");
  EXPECT_THAT(Messages(LoadGraphFile(missing)),
              ElementsAre(missing + ": error: cannot read graph file: No such file or directory"));
  EXPECT_THAT(Messages(LoadGraphFile(dir.Path(""))),
              ElementsAre(HasSubstr("error: cannot read graph file: Is a directory")));
  const std::string top = dir.Write("top.xml", R"(<graph>
  <include file="gone.xml"><set param="x.y" value="1"/></include>
</graph>)");
  // The <set> cannot be checked against a file that could not be read; only the include is
  // reported.
  EXPECT_THAT(Messages(LoadGraphFile(top)),
              ElementsAre(top + ":2: error: cannot read included file \"gone.xml\" (" +
                          dir.Path("gone.xml") + "): No such file or directory"));
}

// A device or an endless pipe would grow memory without bound; text_file.h reads with a limit.
TEST(LoadGraphFileTest, RefusesDevicesAndFilesAboveTheSizeLimit) {
  const TempDir dir;
  EXPECT_THAT(Messages(LoadGraphFile("/dev/zero")),
              ElementsAre("/dev/zero: error: cannot read graph file: it is a character device, "
                          "not a file"));
  const std::string huge = dir.Write("huge.xml", "<graph>");
  fs::resize_file(huge, (std::size_t{16} << 20) + 1);  // sparse: nothing is written or read
  EXPECT_THAT(Messages(LoadGraphFile(huge)),
              ElementsAre(huge + ": error: cannot read graph file: it is larger than the 16 MiB "
                                 "limit for graph files"));
  const std::string top = dir.Write("top.xml", R"(<graph>
  <component name="c" type="t"/>
  <include file="/dev/zero"/>
  <include file="huge.xml"/>
</graph>)");
  EXPECT_THAT(Messages(LoadGraphFile(top)),
              ElementsAre(top + ":3: error: cannot read included file \"/dev/zero\" (/dev/zero): "
                                "it is a character device, not a file",
                          top + ":4: error: cannot read included file \"huge.xml\" (" + huge +
                              "): it is larger than the 16 MiB limit for graph files"));
}

TEST(LoadGraphFileTest, MalformedIncludedFileStopsOnlyThatFile) {
  const TempDir dir;
  const std::string broken = dir.Write("broken.xml", "<graph>\n  <component name=\"x\">\n</graph>");
  const std::string top = dir.Write("top.xml", R"(<graph>
  <include file="broken.xml"><set param="x.k" value="1"/></include>
  <component name="y" type="t" rate="-1"/>
</graph>)");
  const LoadedGraph loaded = LoadGraphFile(top);
  EXPECT_THAT(Messages(loaded),
              ElementsAre(broken + ":2: error: malformed XML: an end tag does not match the open "
                                   "element (at <component>)",
                          top + ":3: error: attribute rate of <component>: rate -1 Hz is out of "
                                "range [1e-06, 1e+06] Hz (a period from 1 us to 11.6 days)"));
  EXPECT_THAT(loaded.graph.components, SizeIs(1));
}

TEST(LoadGraphTextTest, ReportsSetsForComponentsOutsideTheIncludedFiles) {
  const TempDir dir;
  dir.Write("plant.xml", R"(<graph>
  <component name="plant" type="t"/>
  <component name="sensor" type="t"/>
</graph>)");
  dir.Write("empty.xml", "<graph/>");
  const std::string top = dir.Write("top.xml", R"(<graph>
  <component name="pid" type="t"/>
  <include file="plant.xml">
    <set param="pid.kp" value="1"/>
    <set param="plnat.gain" value="1"/>
    <set param="gain" value="1"/>
    <set param=".gain" value="1"/>
    <set param="plant." value="1"/>
    <set param="plant.gain"/>
    <set value="1"/>
  </include>
  <include file="empty.xml"><set param="pid.kd" value="0"/></include>
</graph>)");
  EXPECT_THAT(
      Messages(LoadGraphFile(top)),
      ElementsAre(top + ":4: error: <set param=\"pid.kp\">: component \"pid\" is not defined in "
                        "plant.xml or the files it includes; components there: plant, sensor",
                  top + ":5: error: <set param=\"plnat.gain\">: component \"plnat\" is not "
                        "defined in plant.xml or the files it includes; did you mean \"plant\"? "
                        "components there: plant, sensor",
                  top + ":6: error: <set param=\"gain\">: expected component.parameter",
                  top + ":7: error: <set param=\".gain\">: expected component.parameter",
                  top + ":8: error: <set param=\"plant.\">: expected component.parameter",
                  top + ":9: error: <set> is missing required attribute \"value\"",
                  top + ":10: error: <set> is missing required attribute \"param\"",
                  top + ":12: error: <set param=\"pid.kd\">: component \"pid\" is not defined "
                        "in empty.xml or the files it includes; it defines no components"));
}

TEST(LoadGraphTextTest, ReportsEveryProblemInOnePass) {
  const std::vector<std::string> errors = Errors(R"(<graph domain="x">
  <component name="a" type="t" rate="slow">
    <param name="k"/>
    <inptu port="i" topic="t"/>
  </component>
  <component name="a" type="t"/>
  <topic name="t" depth="-1"/>
</graph>)");
  EXPECT_THAT(errors, ElementsAre(HasSubstr("graph.xml:1:"), HasSubstr("graph.xml:2:"),
                                  HasSubstr("graph.xml:3:"), HasSubstr("graph.xml:4:"),
                                  HasSubstr("graph.xml:6:"), HasSubstr("graph.xml:7:")));
}

TEST(LoadGraphTextTest, NastyInputsBecomeDiagnostics) {
  EXPECT_THAT(Errors(""), ElementsAre("graph.xml: error: malformed XML: the file is empty"));
  EXPECT_THAT(Errors("   \n  "), ElementsAre("graph.xml: error: malformed XML: the file is empty"));
  EXPECT_THAT(Errors("this is not XML"),
              ElementsAre("graph.xml:1: error: malformed XML: text outside the root element, or "
                          "a stray '<' or '&'"));
  EXPECT_THAT(Errors("{\"graph\": {\"name\": \"json\"}}"),
              ElementsAre(HasSubstr("graph.xml:1: error: malformed XML: ")));
  EXPECT_THAT(Errors("<graph>\n<component name=\"a\" type=\"t\">\n"),
              ElementsAre("graph.xml:2: error: malformed XML: the document is not well-formed "
                          "(is an element left open?)"));
  EXPECT_THAT(Errors("<graph name=\"a\" name=\"b\"/>"),
              ElementsAre("graph.xml:1: error: malformed XML: an attribute is malformed, "
                          "unquoted or given twice (at <graph>)"));
  EXPECT_THAT(Errors("<graph name=unquoted/>"),
              ElementsAre(HasSubstr("an attribute is malformed, unquoted or given twice")));
  EXPECT_THAT(Errors("<robot name=\"neck\"/>"),
              ElementsAre("graph.xml:1: error: root element is <robot>; a graph file holds one "
                          "<graph> element"));
  EXPECT_THAT(Errors("<!-- only a comment -->"),
              ElementsAre("graph.xml: error: no root element; a graph file holds one <graph> "
                          "element"));
  EXPECT_THAT(Errors("<graph/>\n<graph/>"),
              ElementsAre("graph.xml:2: error: <graph> after the <graph> element; a graph file "
                          "holds one <graph>"));
  EXPECT_THAT(Errors("<graph>\n  stray words\n  <![CDATA[more]]>\n</graph>"),
              ElementsAre(HasSubstr("unexpected text \"stray words\" in <graph>"),
                          HasSubstr("unexpected text \"more\" in <graph>")));
  EXPECT_THAT(Errors("<graph><component name=\"a\" type=\"t\">text</component></graph>"),
              ElementsAre("graph.xml:1: error: unexpected text \"text\" in <component>"));
  EXPECT_THAT(Errors(std::string("<graph>\0\xff\xfe</graph>", 18)),
              Contains(HasSubstr("graph.xml")));
  EXPECT_THAT(Errors("<graph domain=\"4\xff\" seed=\"&#x1F600;\"><topic name=\"t\" "
                     "depth=\"&lt;3\" export=\"\"/></graph>"),
              ElementsAre(HasSubstr("attribute domain of <graph>: value \"4\xff\" is not an "
                                    "integer"),
                          HasSubstr("attribute seed of <graph>"),
                          HasSubstr("attribute depth of <topic>: value \"<3\" is not an integer"),
                          HasSubstr("attribute export of <topic>: value \"\" is not a bool")));
  EXPECT_THAT(Errors(std::string(5000, '<') + "graph"), Not(IsEmpty()));
  std::string nested = "<graph>";
  for (int i = 0; i < 1000; ++i) nested += "<component>";
  EXPECT_THAT(Errors(nested),
              ElementsAre(HasSubstr("malformed XML: elements are nested more than 100 deep")));
}

TEST(ApplyOverridesTest, AppendsSettingsSoThatTheLastOneWins) {
  LoadedGraph loaded = LoadGraphText(R"(<graph>
  <component name="pid" type="t"><param name="kp" value="1"/></component>
</graph>)",
                                     "graph.xml");
  ApplyOverrides({"pid.kp=2", "pid.kp=3", "pid.gains.kd=a=b", "pid.label="}, loaded);
  ASSERT_THAT(Messages(loaded), IsEmpty());
  const auto& parameters = loaded.graph.components[0].parameters;
  ASSERT_THAT(parameters, SizeIs(5));
  EXPECT_EQ(parameters[1].name, "kp");
  EXPECT_EQ(parameters[1].value, "2");
  EXPECT_EQ(parameters[1].where.ToString(), "command line");
  EXPECT_EQ(parameters[2].value, "3");
  // The component name ends at the first '.', the value starts after the first '='.
  EXPECT_EQ(parameters[3].name, "gains.kd");
  EXPECT_EQ(parameters[3].value, "a=b");
  EXPECT_EQ(parameters[4].name, "label");
  EXPECT_EQ(parameters[4].value, "");
}

TEST(ApplyOverridesTest, ReportsMalformedOverridesAndUnknownComponents) {
  LoadedGraph loaded = LoadGraphText(R"(<graph>
  <component name="pid" type="t"/>
  <component name="plant" type="t"/>
</graph>)",
                                     "graph.xml");
  ApplyOverrides({"pid.kp", "kp=2", "=2", ".kp=2", "pid.=2", "pdi.kp=2", "motor.kp=2"}, loaded);
  EXPECT_THAT(
      Messages(loaded),
      ElementsAre(
          "command line: error: override \"pid.kp\": expected component.parameter=value",
          "command line: error: override \"kp=2\": expected component.parameter=value",
          "command line: error: override \"=2\": expected component.parameter=value",
          "command line: error: override \".kp=2\": expected component.parameter=value",
          "command line: error: override \"pid.=2\": expected component.parameter=value",
          "command line: error: override \"pdi.kp=2\": no component \"pdi\" in the graph; did "
          "you mean \"pid\"? components: pid, plant",
          "command line: error: override \"motor.kp=2\": no component \"motor\" in the graph; "
          "components: pid, plant"));
  for (const auto& component : loaded.graph.components) {
    EXPECT_THAT(component.parameters, IsEmpty());
  }
}

// ---- Hosts (docs/graph-format.md, "<host>") ----

TEST(LoadGraphFileTest, PlacesComponentsOnTheirOwnHostElseTheNearestIncludes) {
  const TempDir dir;
  dir.Write("drivers.xml", R"(<graph>
  <component name="imu" type="t"/>
  <component name="display" type="t" host="pc"/>
  <include file="leaf.xml"/>
  <include file="leaf2.xml" host="pc"/>
</graph>)");
  dir.Write("leaf.xml", R"(<graph><component name="valve" type="t"/></graph>)");
  dir.Write("leaf2.xml", R"(<graph><component name="logger" type="t"/></graph>)");
  const std::string top = dir.Write("top.xml", R"(<graph name="robot">
  <host name="robot"/>
  <host name="pc"/>
  <include file="drivers.xml" host="robot"/>
  <component name="control" type="t" host="pc"/>
  <component name="loose" type="t"/>
</graph>)");
  const LoadedGraph loaded = LoadGraphFile(top);
  ASSERT_THAT(Messages(loaded), IsEmpty());
  ASSERT_THAT(loaded.graph.hosts, SizeIs(2));
  EXPECT_EQ(loaded.graph.hosts[0].name, "robot");
  EXPECT_EQ(loaded.graph.hosts[1].where.ToString(), top + ":3");
  std::vector<std::string> placed;
  for (const ComponentSpec& component : loaded.graph.components) {
    placed.push_back(component.name + "@" + component.host);
  }
  // The include's host reaches into the files it includes; a component's own host wins, and so
  // does a nested include's; after an include, its host no longer applies.
  EXPECT_THAT(placed, ElementsAre("imu@robot", "display@pc", "valve@robot", "logger@pc",
                                  "control@pc", "loose@"));
}

TEST(LoadGraphFileTest, OnlyTheTopLevelFileDeclaresHostsAndEachOnce) {
  const TempDir dir;
  dir.Write("part.xml", R"(<graph>
  <host name="robot"/>
  <component name="x" type="t"/>
</graph>)");
  const std::string top = dir.Write("top.xml", R"(<graph>
  <host name="robot"/>
  <host name="robot"/>
  <host/>
  <include file="part.xml"/>
</graph>)");
  const std::string part = dir.Path("part.xml");
  EXPECT_THAT(
      Messages(LoadGraphFile(top)),
      ElementsAre(top + ":3: error: host \"robot\" is declared twice; first at " + top + ":2",
                  top + ":4: error: <host> is missing required attribute \"name\"",
                  part + ":2: error: only the top-level graph file may declare a <host>; " + part +
                      " is included (place its components with <include host=...>)"));
}

}  // namespace
}  // namespace plexus::graph
