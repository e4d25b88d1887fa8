// Hosts that disappear and return, and lossy links (docs/deployment.md, "Losing and regaining a
// host", "Lossy links"): one partitioned graph run as real `plexus run --host` processes on three
// machines of a LAN of network namespaces (tests/support/netns.h). Links are cut and made lossy
// with nftables rules on a machine's eth0, inside its namespace.
//
// Bounds are generous on purpose (the machine is shared with builds): a lost writer must be
// noticed within kNoticeBound = 3 leases + 2 s of its end, and a returning one must resume its
// readers within kResumeBound. bench/netns_links.sh measures the real times. Each test has a
// domain of its own (197-199).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <regex>
#include <string>

#include "support/files.h"
#include "support/netns.h"
#include "support/process.h"

namespace plexus {
namespace {

using testing::ChildProcess;
using ::testing::HasSubstr;
using testing::NetnsLan;
using ::testing::Not;
using testing::ProcessResult;
using testing::TemporaryDirectory;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

const std::string kPlexus = std::string(PLEXUS_BINARY_DIR) + "/bin/plexus";
const std::string kNft = "/usr/sbin/nft";
constexpr auto kLease = 200ms;  // the topic's liveliness_ms below
constexpr auto kNoticeBound = 3 * kLease + 2s;
// A killed writer's replacement is a new participant: discovered (its first announcements are
// sent at once, then every lease_ms / 4 = 250 ms) and matched, a few hundred ms here. A cut link
// that outlived the 1 s participant lease needs the same rediscovery.
constexpr auto kResumeBound = 10s;

// The sensor host writes "measurement"; the controller and monitor hosts each hold a Pid that
// requires it. A 1 s participant lease, so that a dead sensor is also forgotten within a second.
constexpr const char* kGraph = R"(<graph name="links" domain="DOMAIN">
  <discovery lease_ms="1000"/>
  <host name="sensor"/>
  <host name="controller"/>
  <host name="monitor"/>
  <topic name="measurement" liveliness_ms="200"/>
  <component name="sensor" type="std/SignalSource" rate="100" host="sensor">
    <param name="amplitude" value="0.5"/>
    <output port="y" topic="measurement"/>
  </component>
  <component name="reference" type="std/SignalSource" rate="100" host="controller">
    <output port="y" topic="reference"/>
  </component>
  <component name="pid" type="std/Pid" rate="100" host="controller">
    <input port="reference" topic="reference"/>
    <input port="measurement" topic="measurement"/>
    <output port="command" topic="command"/>
  </component>
  <component name="reference2" type="std/SignalSource" rate="100" host="monitor">
    <output port="y" topic="reference2"/>
  </component>
  <component name="pid2" type="std/Pid" rate="100" host="monitor">
    <input port="reference" topic="reference2"/>
    <input port="measurement" topic="measurement"/>
    <output port="command" topic="command2"/>
  </component>
</graph>
)";

std::string WriteFile(const TemporaryDirectory& directory, const std::string& name,
                      std::string text, const std::string& domain) {
  text.replace(text.find("DOMAIN"), 6, domain);
  const std::string path = directory / name;
  std::ofstream(path) << text;
  return path;
}

std::string Milliseconds(Clock::duration duration) {
  return std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(duration).count()) +
         " ms";
}

// nftables commands run inside `machine`'s namespace; true when nft accepted them.
bool Nft(const NetnsLan& lan, int machine, const std::string& commands) {
  const ProcessResult result = testing::RunProcess(lan.In(machine, {kNft, commands}), {}, 30s);
  EXPECT_EQ(result.exit_code, 0) << "nft " << commands << ": " << result.err;
  return result.exit_code == 0;
}

// Every packet in and out of `machine`'s eth0 dropped (`percent` = 100) or dropped at random
// with that probability, each way; RestoreLink() removes the rules.
bool DegradeLink(const NetnsLan& lan, int machine, int percent) {
  const std::string drop =
      percent >= 100 ? "drop" : "numgen random mod 100 < " + std::to_string(percent) + " drop";
  return Nft(lan, machine,
             "add table inet plexus_links; "
             "add chain inet plexus_links in { type filter hook input priority 0; }; "
             "add chain inet plexus_links out { type filter hook output priority 0; }; "
             "add rule inet plexus_links in iifname \"eth0\" " +
                 drop + "; add rule inet plexus_links out oifname \"eth0\" " + drop);
}
bool RestoreLink(const NetnsLan& lan, int machine) {
  return Nft(lan, machine, "delete table inet plexus_links");
}

// Reads `child`'s output for `duration`: a window of traffic, not a wait for a result (a NUL
// never appears in its log).
void KeepReading(ChildProcess& child, std::chrono::milliseconds duration) {
  child.WaitForStderr(std::string(1, '\0'), duration);
}

struct LanHosts {
  LanHosts(const NetnsLan& lan, const std::string& domain)
      : lan(lan), graph(WriteFile(directory, "links.xml", kGraph, domain)) {
    controller = Start(1, "controller");
    monitor = Start(2, "monitor");
    sensor = Start(0, "sensor");
  }

  std::unique_ptr<ChildProcess> Start(int machine, const std::string& host) {
    // Debug, for the line that says a reader matched the sensor's writer; no supervisor, so that
    // kill -9 ends the host and nothing publishes for it.
    return std::make_unique<ChildProcess>(
        lan.In(machine, {kPlexus, "run", graph, "--host", host, "--no-supervisor", "--output-dir",
                         directory.str()}),
        std::vector<std::string>{"PLEXUS_LOG_LEVEL=debug"});
  }

  const NetnsLan& lan;
  TemporaryDirectory directory;
  std::string graph;
  std::unique_ptr<ChildProcess> controller;
  std::unique_ptr<ChildProcess> monitor;
  std::unique_ptr<ChildProcess> sensor;
};

const std::string kHeld = "component \"pid\" (std/Pid) held";
const std::string kHeld2 = "component \"pid2\" (std/Pid) held";
const std::string kResumed = "component \"pid\" (std/Pid) resumed";
const std::string kResumed2 = "component \"pid2\" (std/Pid) resumed";
const std::string kLostWriter = "topic \"measurement\": its writer in plexus/links@sensor (pid ";

// Waits until both readers hold the sensor's writer alive (matched, and its liveliness seen: a
// writer lost before that was never alive, and only its participant lease would notice it).
void WaitUntilAlive(LanHosts& hosts) {
  const std::string alive = "topic \"measurement\": liveliness of plexus/links@sensor";
  ASSERT_TRUE(hosts.controller->WaitForStderr(alive, 30s)) << hosts.controller->err();
  ASSERT_TRUE(hosts.monitor->WaitForStderr(alive, 30s)) << hosts.monitor->err();
}

// After the sensor went away at `gone`: both readers say which host and topic they lost and hold
// their Pid within kNoticeBound. Prints the times.
void ExpectNoticed(LanHosts& hosts, std::size_t controller_from, std::size_t monitor_from,
                   Clock::time_point gone, const std::string& how) {
  EXPECT_TRUE(hosts.controller->WaitForStderr(kHeld, kNoticeBound, controller_from))
      << hosts.controller->err();
  const Clock::duration controller_noticed = Clock::now() - gone;
  EXPECT_TRUE(hosts.monitor->WaitForStderr(kHeld2, kNoticeBound, monitor_from))
      << hosts.monitor->err();
  const Clock::duration monitor_noticed = Clock::now() - gone;
  EXPECT_NE(hosts.controller->err().find(kLostWriter, controller_from), std::string::npos)
      << hosts.controller->err();
  EXPECT_NE(hosts.monitor->err().find(kLostWriter, monitor_from), std::string::npos)
      << hosts.monitor->err();
  // The Pid's safe value: the held line lists it.
  EXPECT_THAT(hosts.controller->err().substr(controller_from), HasSubstr("safe values written: "));
  std::printf("%s: held on the controller after %s, on the monitor after %s (bound %s)\n",
              how.c_str(), Milliseconds(controller_noticed).c_str(),
              Milliseconds(monitor_noticed).c_str(), Milliseconds(kNoticeBound).c_str());
}

void ExpectResumed(LanHosts& hosts, std::size_t controller_from, std::size_t monitor_from,
                   Clock::time_point back, const std::string& how) {
  EXPECT_TRUE(hosts.controller->WaitForStderr(kResumed, kResumeBound, controller_from))
      << hosts.controller->err();
  const Clock::duration controller_resumed = Clock::now() - back;
  EXPECT_TRUE(hosts.monitor->WaitForStderr(kResumed2, kResumeBound, monitor_from))
      << hosts.monitor->err();
  const Clock::duration monitor_resumed = Clock::now() - back;
  std::printf("%s: resumed on the controller after %s, on the monitor after %s (bound %s)\n",
              how.c_str(), Milliseconds(controller_resumed).c_str(),
              Milliseconds(monitor_resumed).c_str(), Milliseconds(kResumeBound).c_str());
}

TEST(Links, AKilledHostIsNoticedByEveryOtherHostAndItsRestartResumesThem) {
  PLEXUS_SKIP_WITHOUT_NETNS();
  NetnsLan lan({.hosts = 3});
  LanHosts hosts(lan, "197");
  WaitUntilAlive(hosts);

  const std::size_t controller_from = hosts.controller->err().size();
  const std::size_t monitor_from = hosts.monitor->err().size();
  hosts.sensor->Signal(SIGKILL);
  const Clock::time_point gone = Clock::now();
  hosts.sensor->Wait();
  ExpectNoticed(hosts, controller_from, monitor_from, gone, "kill -9");

  const std::size_t controller_back = hosts.controller->err().size();
  const std::size_t monitor_back = hosts.monitor->err().size();
  hosts.sensor = hosts.Start(0, "sensor");
  ExpectResumed(hosts, controller_back, monitor_back, Clock::now(), "restart");
}

TEST(Links, ACutLinkIsNoticedByEveryOtherHostAndItsRestorationResumesThem) {
  PLEXUS_SKIP_WITHOUT_NETNS({.multicast = false});  // (nft is needed as for blocking multicast)
  NetnsLan lan({.hosts = 3});
  LanHosts hosts(lan, "198");
  WaitUntilAlive(hosts);

  const std::size_t controller_from = hosts.controller->err().size();
  const std::size_t monitor_from = hosts.monitor->err().size();
  ASSERT_TRUE(DegradeLink(lan, 0, 100));
  const Clock::time_point gone = Clock::now();
  ExpectNoticed(hosts, controller_from, monitor_from, gone, "link cut");
  // Past the 1 s participant lease: the readers forget the sensor's participant altogether, and
  // must discover it again.
  EXPECT_TRUE(hosts.controller->WaitForStderr("stopped answering", 5s, controller_from))
      << hosts.controller->err();

  const std::size_t controller_back = hosts.controller->err().size();
  const std::size_t monitor_back = hosts.monitor->err().size();
  ASSERT_TRUE(RestoreLink(lan, 0));
  ExpectResumed(hosts, controller_back, monitor_back, Clock::now(), "link restored");
  // The sensor never stopped: it ran on through the outage.
  EXPECT_THAT(hosts.sensor->err(), Not(HasSubstr("error")));
}

// Two 200 Hz signals from the sensor host to the reader host, one reliable and one best effort;
// the reader's Gains are triggered by them. The reliable one holds 2 s of samples, 20 heartbeats
// (dds_settings.h): with 0.5 s (depth 100), 2 runs in 12 lost a sample or two at 20 % loss.
constexpr const char* kLossGraph = R"(<graph name="loss" domain="DOMAIN">
  <host name="sensor"/>
  <host name="reader"/>
  <topic name="reliable_signal" reliability="reliable" depth="400"/>
  <topic name="best_effort_signal" reliability="best_effort"/>
  <component name="source" type="std/SignalSource" rate="200" host="sensor">
    <output port="y" topic="reliable_signal"/>
  </component>
  <component name="source2" type="std/SignalSource" rate="200" host="sensor">
    <output port="y" topic="best_effort_signal"/>
  </component>
  <component name="gain" type="std/Gain" host="reader">
    <input port="u" topic="reliable_signal"/>
    <output port="y" topic="scaled"/>
  </component>
  <component name="gain2" type="std/Gain" host="reader">
    <input port="u" topic="best_effort_signal"/>
    <output port="y" topic="scaled2"/>
  </component>
</graph>
)";

TEST(Links, AtTwentyPercentLossTheReliableTopicMissesNothingAndTheBestEffortOneCountsItsLoss) {
  PLEXUS_SKIP_WITHOUT_NETNS({.multicast = false});  // (nft is needed as for blocking multicast)
  NetnsLan lan({.hosts = 2});
  TemporaryDirectory directory;
  const std::string path = WriteFile(directory, "loss.xml", kLossGraph, "199");
  ChildProcess reader(lan.In(1, {kPlexus, "run", path, "--host", "reader", "--no-supervisor",
                                 "--output-dir", directory.str()}),
                      {"PLEXUS_LOG_LEVEL=debug"});
  ChildProcess sensor(lan.In(0, {kPlexus, "run", path, "--host", "sensor", "--no-supervisor",
                                 "--output-dir", directory.str()}));
  ASSERT_TRUE(reader.WaitForStderr("topic \"reliable_signal\": matched a writer", 30s))
      << reader.err();
  ASSERT_TRUE(reader.WaitForStderr("topic \"best_effort_signal\": matched a writer", 30s))
      << reader.err();

  ASSERT_TRUE(DegradeLink(lan, 0, 20));
  // The best-effort topic says so as soon as it misses a sample: at 20 % each way within the
  // first few of its 200 per second.
  EXPECT_TRUE(reader.WaitForStderr("samples lost before sample", 10s)) << reader.err();
  EXPECT_TRUE(std::regex_search(
      reader.err(), std::regex("topic \"best_effort_signal\": [0-9]+ samples lost before sample")))
      << reader.err();
  // Two more seconds of traffic through the lossy link (400 samples of each topic), then the link
  // is restored and the reader stopped: what it counted is reported at its end.
  KeepReading(reader, 2s);
  ASSERT_TRUE(RestoreLink(lan, 0));
  reader.Signal(SIGINT);
  const ProcessResult ended = reader.Wait();
  EXPECT_EQ(ended.exit_code, 0) << ended.err;
  const std::regex best_effort_loss(
      "topic \"best_effort_signal\": ([0-9]+) samples of its writer never arrived, in "
      "([0-9]+) gaps of its sequence numbers \\(lost on the network or while cut off\\); 0 came "
      "out of order");
  std::smatch match;
  ASSERT_TRUE(std::regex_search(ended.err, match, best_effort_loss)) << ended.err;
  // About 20 % of at least 400 samples; at least 5 % of them, whatever the load.
  EXPECT_GE(std::stoull(match[1]), 20u) << ended.err;
  // Nothing lost, nothing out of order: no loss line at all for the reliable topic.
  EXPECT_FALSE(std::regex_search(
      ended.err, std::regex("topic \"reliable_signal\": [0-9]+ samples of its writer never")))
      << ended.err;
  EXPECT_THAT(ended.err, Not(HasSubstr("topic \"reliable_signal\": 0 samples")));
  std::printf("best effort: %s samples lost in %s gaps\n", match[1].str().c_str(),
              match[2].str().c_str());
}

}  // namespace
}  // namespace plexus
