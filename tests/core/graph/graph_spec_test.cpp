// The limits of a graph's values, the machine's CPUs, the order problems are reported in, and
// the part of a partitioned graph that one host runs.
#include "graph/graph_spec.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sched.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "graph/graph_xml.h"

namespace plexus::graph {
namespace {

using ::testing::ElementsAre;
using ::testing::IsEmpty;
using ::testing::Not;

TEST(CheckRateTest, TakesPeriodsFromOneMicrosecondToAMillionSeconds) {
  EXPECT_EQ(CheckRate(1e6), "");
  EXPECT_EQ(CheckRate(1e-6), "");
  EXPECT_EQ(CheckRate(100.0), "");
  // The period rounds to 0 ns (which the executor takes for "input-triggered") or overflows.
  EXPECT_EQ(CheckRate(3e9),
            "rate 3e+09 Hz is out of range [1e-06, 1e+06] Hz (a period from 1 us "
            "to 11.6 days)");
  EXPECT_EQ(CheckRate(1e-10),
            "rate 1e-10 Hz is out of range [1e-06, 1e+06] Hz (a period from 1 "
            "us to 11.6 days)");
  EXPECT_NE(CheckRate(std::nextafter(1e6, 2e6)), "");
  EXPECT_NE(CheckRate(std::nextafter(1e-6, 0.0)), "");
  EXPECT_NE(CheckRate(0.0), "");
  EXPECT_NE(CheckRate(std::nan("")), "");
  EXPECT_NE(CheckRate(std::numeric_limits<double>::infinity()), "");
  // Both ends are exact in integer nanoseconds.
  EXPECT_EQ(SecondsToNs(1.0 / kMaxRateHz), 1'000);
  EXPECT_EQ(SecondsToNs(1.0 / kMinRateHz), 1'000'000'000'000'000);
}

TEST(AvailableCpusTest, AreTheCpusThisProcessMayRunOn) {
  const std::vector<int> cpus = AvailableCpus();
  ASSERT_THAT(cpus, Not(IsEmpty()));
  EXPECT_TRUE(std::is_sorted(cpus.begin(), cpus.end()));
  EXPECT_EQ(std::adjacent_find(cpus.begin(), cpus.end()), cpus.end());
  cpu_set_t set;
  ASSERT_EQ(sched_getaffinity(0, sizeof set, &set), 0);
  EXPECT_EQ(static_cast<int>(cpus.size()), CPU_COUNT(&set));
  for (const int cpu : cpus) EXPECT_TRUE(CPU_ISSET(cpu, &set)) << cpu;
}

TEST(CheckCpusAvailableTest, NamesTheMissingAndTheAvailableCpus) {
  EXPECT_EQ(CheckCpusAvailable({0, 1}, {0, 1}), "");
  EXPECT_EQ(CheckCpusAvailable({}, {0}), "");
  EXPECT_EQ(CheckCpusAvailable({64}, {0, 1}),
            "CPU 64 is not available to this process; it may run on CPUs 0, 1");
  EXPECT_EQ(CheckCpusAvailable({9, 4, 9, 6}, {0, 1, 2, 3, 5, 7, 8, 10, 11, 12}),
            "CPUs 4, 6, 9 are not available to this process; it may run on CPUs 0-3, 5, 7, 8, "
            "10-12");
  // Unknown: nothing to compare with.
  EXPECT_EQ(CheckCpusAvailable({64}, {}), "");
}

TEST(SortByLocationTest, TheFirstFileThenOthersByNameThenTheCommandLine) {
  std::vector<Diagnostic> diagnostics = {{{kCommandLine, 0}, "a"}, {{"t.test.xml", 9}, "b"},
                                         {{"graph.xml", 2}, "c"},  {{"t.test.xml", 3}, "d"},
                                         {{"data.csv", 5}, "e"},   {{"t.test.xml", 3}, "f"},
                                         {{"t.test.xml", 0}, "g"}, {{"graph.xml", 1}, "h"}};
  SortByLocation(diagnostics, "t.test.xml");
  std::vector<std::string> order;
  for (const Diagnostic& diagnostic : diagnostics) order.push_back(diagnostic.message);
  // Within one line, as found.
  EXPECT_THAT(order, ElementsAre("g", "d", "f", "b", "e", "h", "c", "a"));
}

TEST(SelectHostTest, KeepsThatHostsComponentsAndNamesThePart) {
  LoadedGraph loaded = LoadGraphText(R"(<graph name="arm">
  <host name="robot"/>
  <host name="pc"/>
  <topic name="s" reliability="best_effort"/>
  <component name="wave" type="t" host="robot"/>
  <component name="sink" type="t" host="pc"/>
  <component name="motor" type="t" host="robot"/>
</graph>)",
                                     "arm.xml");
  ASSERT_THAT(loaded.errors, ::testing::IsEmpty());
  GraphSpec graph = loaded.graph;
  ASSERT_TRUE(SelectHost(graph, "robot").ok());
  EXPECT_EQ(graph.name, "arm@robot");
  ASSERT_EQ(graph.components.size(), 2u);
  EXPECT_EQ(graph.components[0].name, "wave");
  EXPECT_EQ(graph.components[1].name, "motor");
  ASSERT_EQ(graph.hosts.size(), 1u);
  EXPECT_EQ(graph.hosts[0].name, "robot");
  // The declared QoS stays, for the writer here and the reader in the other part alike.
  ASSERT_EQ(graph.topics.size(), 1u);
  EXPECT_EQ(graph.topics[0].qos.reliability, Reliability::kBestEffort);

  graph = loaded.graph;
  const Status unknown = SelectHost(graph, "robto");
  EXPECT_EQ(unknown.message(),
            "--host \"robto\": graph arm.xml:1 declares no such host; did you mean \"robot\"? "
            "its hosts: robot, pc");
  EXPECT_EQ(graph.components.size(), 3u);  // left as it was
}

TEST(SelectHostTest, RefusesAGraphWithoutHosts) {
  GraphSpec graph{.file = "loop.xml"};
  EXPECT_EQ(SelectHost(graph, "pc").message(),
            "--host \"pc\": graph loop.xml declares no <host>, so it is not partitioned; run it "
            "whole, without --host");
}

}  // namespace
}  // namespace plexus::graph
