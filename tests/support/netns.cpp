#include "support/netns.h"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "support/process.h"

namespace plexus::testing {

namespace {

const std::string kScript = std::string(PLEXUS_SOURCE_DIR) + "/tests/support/netns-lan.sh";
const std::string kIp = "/usr/sbin/ip";
constexpr const char* kNetnsDirectory = "/run/netns";
constexpr const char* kPrefix = "plx";  // plx<pid>-<counter>-h<i>, plx<pid>-<counter>-lan

ProcessResult RunScript(const std::vector<std::string>& arguments) {
  std::vector<std::string> argv = {"/bin/bash", kScript};
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  return RunProcess(argv, {}, std::chrono::seconds(30));
}

bool Executable(const std::string& path) { return access(path.c_str(), X_OK) == 0; }

// Namespaces of test processes that have ended, by the pid in their names.
void RemoveStale() {
  std::error_code error;
  std::vector<std::string> prefixes;
  for (const auto& entry : std::filesystem::directory_iterator(kNetnsDirectory, error)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(kPrefix, 0) != 0) continue;
    const std::size_t dash = name.find('-');
    const std::size_t second = name.find('-', dash + 1);
    if (dash == std::string::npos || second == std::string::npos) continue;
    const std::string pid = name.substr(3, dash - 3);
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    if (kill(std::stoi(pid), 0) == 0 || errno != ESRCH) continue;
    prefixes.push_back(name.substr(0, second));
  }
  for (const std::string& prefix : prefixes) RunScript({"down", prefix});
}

}  // namespace

std::string NetnsLan::WhyUnavailable(const Options& options) {
  if (geteuid() != 0) return "not root (ip netns needs CAP_SYS_ADMIN)";
  if (!Executable(kIp)) return kIp + " is missing (apt-get install iproute2)";
  if (!options.multicast && !Executable("/usr/sbin/nft")) {
    return "/usr/sbin/nft is missing, needed to block multicast (apt-get install nftables)";
  }
  return "";
}

NetnsLan::NetnsLan(const Options& options) : hosts_(options.hosts) {
  static int counter = 0;
  prefix_ = kPrefix + std::to_string(getpid()) + "-" + std::to_string(counter++);
  RemoveStale();
  std::vector<std::string> arguments = {"up", prefix_, std::to_string(hosts_)};
  if (!options.multicast) arguments.push_back("no-multicast");
  const ProcessResult result = RunScript(arguments);
  if (result.exit_code != 0) {
    RunScript({"down", prefix_});
    throw std::runtime_error("netns-lan.sh up " + prefix_ + " failed (exit " +
                             std::to_string(result.exit_code) + "): " + result.err);
  }
}

NetnsLan::~NetnsLan() {
  const ProcessResult result = RunScript({"down", prefix_});
  if (result.exit_code != 0) ADD_FAILURE() << "netns-lan.sh down " << prefix_ << ": " << result.err;
}

std::string NetnsLan::Namespace(int host) const { return prefix_ + "-h" + std::to_string(host); }

std::string NetnsLan::Address(int host) { return "10.200.0." + std::to_string(host + 1); }

std::vector<std::string> NetnsLan::In(int host, const std::vector<std::string>& argv) const {
  std::vector<std::string> wrapped = {kIp, "netns", "exec", Namespace(host)};
  wrapped.insert(wrapped.end(), argv.begin(), argv.end());
  return wrapped;
}

int NetnsLan::SocketIn(int host, int domain, int type) const {
  // setns() moves only the calling thread, so a thread of its own enters and ends there.
  const std::string path = std::string(kNetnsDirectory) + "/" + Namespace(host);
  int fd = -1;
  std::thread([&] {
    const int ns = open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (ns < 0) return;
    if (setns(ns, CLONE_NEWNET) == 0) fd = socket(domain, type | SOCK_CLOEXEC, 0);
    close(ns);
  }).join();
  return fd;
}

}  // namespace plexus::testing
