// Machines in tests: Linux network namespaces on one LAN (tests/support/netns-lan.sh builds and
// removes it; bench scripts use the same script), so that what crosses between "machines" crosses
// real network stacks, veths and a switch, never one loopback. Needs root, iproute2 and, to block
// multicast, nftables; tests skip without them:
//
//   PLEXUS_SKIP_WITHOUT_NETNS();
//   testing::NetnsLan lan({.hosts = 2, .multicast = false});
//   testing::ChildProcess host(lan.In(0, {kPlexus, "run", graph}));   // after the LAN: killed
//   first
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace plexus::testing {

struct NetnsLanOptions {
  int hosts = 2;
  bool multicast = true;  // false: the switch drops every IPv4 multicast frame
};

class NetnsLan {
 public:
  using Options = NetnsLanOptions;  // (outside the class: its default arguments need it whole)

  // Why namespaces cannot be made here ("not root", "ip is missing"), or "" when they can.
  static std::string WhyUnavailable(const Options& options = {});

  // Builds the LAN: namespaces named after this process and a counter, so parallel tests never
  // share one; first it removes those left by test processes that no longer run (killed by a
  // timeout before their destructor ran). Throws std::runtime_error with the script's output.
  explicit NetnsLan(const Options& options);
  // Kills what still runs in the namespaces and deletes them.
  ~NetnsLan();
  NetnsLan(const NetnsLan&) = delete;
  NetnsLan& operator=(const NetnsLan&) = delete;

  int hosts() const { return hosts_; }
  std::string Namespace(int host) const;
  // "10.200.0.<host + 1>", on the LAN's subnet 10.200.0.0/24.
  static std::string Address(int host);
  // `argv` run inside `host`'s namespace (through `ip netns exec`, which execs it: the child's
  // pid is the program's).
  std::vector<std::string> In(int host, const std::vector<std::string>& argv) const;
  // A socket (socket(2)'s arguments) created inside `host`'s namespace; it stays there for its
  // whole life, whichever thread uses it. -1 on failure.
  int SocketIn(int host, int domain, int type) const;

 private:
  std::string prefix_;
  int hosts_ = 0;
};

#define PLEXUS_SKIP_WITHOUT_NETNS(...)                                                \
  do {                                                                                \
    const std::string why = ::plexus::testing::NetnsLan::WhyUnavailable(__VA_ARGS__); \
    if (!why.empty()) GTEST_SKIP() << "network namespaces unavailable: " << why;      \
  } while (false)

}  // namespace plexus::testing
