// Discovery across machines (docs/deployment.md, "Discovery"): real `plexus` hosts and tools in
// network namespaces on one LAN (tests/support/netns.h), one "machine" each. Simple discovery
// (multicast) matches them by default and fails where the network drops multicast; there the
// graph's <discovery mode="server"> with fast-discovery-server, and mode="static" with each
// other's addresses, do match, and so do the DDS tools given the same choice on their command
// line. Each test has a domain of its own (190-194); the namespaces keep them apart anyway.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <memory>
#include <string>

#include "support/files.h"
#include "support/netns.h"
#include "support/process.h"

namespace plexus {
namespace {

using testing::ChildProcess;
using ::testing::HasSubstr;
using testing::NetnsLan;
using testing::ProcessResult;
using testing::TemporaryDirectory;
using namespace std::chrono_literals;

const std::string kPlexus = std::string(PLEXUS_BINARY_DIR) + "/bin/plexus";
const std::string kDiscoveryServer = "/usr/bin/fast-discovery-server";
// Not "of plexus/sensor": a client of a discovery server may match a writer before it hears of
// the writer's participant, and then names it "an unknown participant".
const std::string kMatched = "topic \"measurement\": matched a writer of ";
// Long enough for discovery to fail for want of multicast, not for want of time: every mode
// that can match does in about a second here (bench/netns.sh), and simple discovery announces
// itself every 3 s.
constexpr auto kNoMatchWait = 10s;

// A constant 0.5 on "measurement" (host "sensor"), and a P controller reading it (host
// "controller"); DISCOVERY is where each graph's <discovery> goes.
constexpr const char* kSensorGraph = R"(<graph name="sensor" domain="DOMAIN">
  DISCOVERY
  <component name="sensor" type="std/SignalSource" rate="100">
    <param name="amplitude" value="0.5"/>
    <output port="y" topic="measurement"/>
  </component>
</graph>
)";
constexpr const char* kControllerGraph = R"(<graph name="controller" domain="DOMAIN">
  DISCOVERY
  <component name="reference" type="std/SignalSource" rate="100">
    <output port="y" topic="reference"/>
  </component>
  <component name="pid" type="std/Pid" rate="100">
    <input port="reference" topic="reference"/>
    <input port="measurement" topic="measurement"/>
    <output port="command" topic="command"/>
  </component>
</graph>
)";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  text.replace(text.find(from), from.size(), to);
  return text;
}

std::string WriteGraph(const TemporaryDirectory& directory, const std::string& name,
                       const char* graph, const std::string& domain, const std::string& discovery) {
  const std::string path = directory / (name + ".xml");
  std::ofstream(path) << Replace(Replace(graph, "DOMAIN", domain), "DISCOVERY", discovery);
  return path;
}

// The sensor host on one machine of `lan` and the controller host on another, each with its
// <discovery> element.
struct TwoHosts {
  TwoHosts(const NetnsLan& lan, const std::string& domain, int sensor_machine,
           const std::string& sensor_discovery, int controller_machine,
           const std::string& controller_discovery)
      : sensor(lan.In(sensor_machine,
                      {kPlexus, "run",
                       WriteGraph(directory, "sensor", kSensorGraph, domain, sensor_discovery),
                       "--output-dir", directory.str()})),
        // Debug, for the line that says the controller matched the sensor's writer.
        controller(lan.In(controller_machine, {kPlexus, "run",
                                               WriteGraph(directory, "controller", kControllerGraph,
                                                          domain, controller_discovery),
                                               "--no-supervisor", "--output-dir", directory.str()}),
                   {"PLEXUS_LOG_LEVEL=debug"}) {}

  TemporaryDirectory directory;
  ChildProcess sensor;
  ChildProcess controller;
};

// `plexus topic echo measurement` on `machine` with `options`, until one sample or `timeout`.
ProcessResult EchoOne(const NetnsLan& lan, int machine, const std::string& domain,
                      std::vector<std::string> options, const std::string& timeout) {
  std::vector<std::string> argv = {kPlexus,    "topic", "echo",      "measurement", "--once",
                                   "--domain", domain,  "--timeout", timeout};
  argv.insert(argv.end(), options.begin(), options.end());
  return testing::RunProcess(lan.In(machine, argv), {}, 60s);
}

TEST(Discovery, SimpleDiscoveryMatchesHostsOnTwoMachines) {
  PLEXUS_SKIP_WITHOUT_NETNS();
  NetnsLan lan({.hosts = 3});
  TwoHosts hosts(lan, "190", 0, "", 1, "");
  EXPECT_TRUE(hosts.controller.WaitForStderr(kMatched, 30s)) << hosts.controller.err();
  const ProcessResult echo = EchoOne(lan, 2, "190", {}, "20");
  EXPECT_EQ(echo.exit_code, 0) << echo.err;
  EXPECT_THAT(echo.out, HasSubstr("value: 0.5"));
}

TEST(Discovery, SimpleDiscoveryDoesNotMatchWithoutMulticastWhileStaticPeersDo) {
  PLEXUS_SKIP_WITHOUT_NETNS({.multicast = false});
  NetnsLan lan({.hosts = 3, .multicast = false});
  {
    TwoHosts hosts(lan, "191", 0, "", 1, "");
    EXPECT_FALSE(hosts.controller.WaitForStderr(kMatched, kNoMatchWait)) << hosts.controller.err();
    const ProcessResult echo = EchoOne(lan, 2, "191", {}, "3");
    EXPECT_EQ(echo.exit_code, 1) << echo.err;
    EXPECT_THAT(echo.out, ::testing::Not(HasSubstr("value:")));
  }
  // The same machines, each listing the others.
  TwoHosts hosts(lan, "191", 0, R"(<discovery mode="static" peers="10.200.0.2; 10.200.0.3"/>)", 1,
                 R"(<discovery mode="static" peers="10.200.0.1, 10.200.0.3"/>)");
  EXPECT_TRUE(hosts.controller.WaitForStderr(kMatched, 30s)) << hosts.controller.err();
  const ProcessResult echo =
      EchoOne(lan, 2, "191", {"--static-peers", "10.200.0.1;10.200.0.2"}, "20");
  EXPECT_EQ(echo.exit_code, 0) << echo.err;
  EXPECT_THAT(echo.out, HasSubstr("value: 0.5"));
}

TEST(Discovery, ADiscoveryServerMatchesHostsAndToolsWithoutMulticast) {
  PLEXUS_SKIP_WITHOUT_NETNS({.multicast = false});
  if (access(kDiscoveryServer.c_str(), X_OK) != 0) {
    GTEST_SKIP() << kDiscoveryServer << " is missing (apt-get install fastdds-tools)";
  }
  NetnsLan lan({.hosts = 4, .multicast = false});
  ChildProcess server(
      lan.In(3, {kDiscoveryServer, "-i", "0", "-l", NetnsLan::Address(3), "-p", "11811"}));
  ASSERT_TRUE(server.WaitForStdout("Server is running", 20s)) << server.out() << server.err();
  const std::string discovery = R"(<discovery mode="server" servers="10.200.0.4:11811"/>)";
  TwoHosts hosts(lan, "192", 0, discovery, 1, discovery);
  EXPECT_TRUE(hosts.controller.WaitForStderr(kMatched, 30s)) << hosts.controller.err();
  const ProcessResult echo =
      EchoOne(lan, 2, "192", {"--discovery-server", "10.200.0.4:11811"}, "20");
  EXPECT_EQ(echo.exit_code, 0) << echo.err;
  EXPECT_THAT(echo.out, HasSubstr("value: 0.5"));
  // The tool is a super client: it sees both hosts, not only the writer it reads.
  const ProcessResult nodes =
      testing::RunProcess(lan.In(2, {kPlexus, "node", "list", "--domain", "192",
                                     "--discovery-server", "10.200.0.4:11811", "--timeout", "5"}),
                          {}, 60s);
  EXPECT_EQ(nodes.exit_code, 0) << nodes.err;
  EXPECT_THAT(nodes.out, HasSubstr("plexus/sensor"));
  EXPECT_THAT(nodes.out, HasSubstr("plexus/controller"));
}

TEST(Discovery, ToolsRefuseABadDiscoveryChoiceNamingIt) {
  const ProcessResult both = testing::RunProcess(
      {kPlexus, "topic", "list", "--discovery-server", "10.0.0.1", "--static-peers", "10.0.0.2"});
  EXPECT_EQ(both.exit_code, 3);
  EXPECT_THAT(both.err, HasSubstr("--discovery-server and --static-peers are two ways to "
                                  "discover; give one"));
  const ProcessResult bad =
      testing::RunProcess({kPlexus, "topic", "list"}, {"ROS_STATIC_PEERS=10.0.0.2;robot.local"});
  EXPECT_EQ(bad.exit_code, 3);
  EXPECT_THAT(bad.err, HasSubstr("$ROS_STATIC_PEERS: peer \"robot.local\": not an IPv4 address, "
                                 "such as 10.0.0.2"));
}

}  // namespace
}  // namespace plexus
