#include "graph/graph_spec.h"

#include <sched.h>

#include <algorithm>
#include <cerrno>
#include <limits>
#include <tuple>

#include "plexus/parameters.h"
#include "util/text_distance.h"

namespace plexus::graph {

std::string SourceLocation::ToString() const {
  if (line <= 0) return file;
  return file + ":" + std::to_string(line);
}

std::string Diagnostic::ToString() const { return where.ToString() + ": error: " + message; }

Status SelectHost(GraphSpec& graph, const std::string& host) {
  std::vector<std::string> names;
  for (const HostSpec& declared : graph.hosts) names.push_back(declared.name);
  const std::string where = graph.where.ToString().empty() ? graph.file : graph.where.ToString();
  if (names.empty()) {
    return Status::InvalidArgument("--host " + util::Quoted(host) + ": graph " + where +
                                   " declares no <host>, so it is not partitioned; run it whole, "
                                   "without --host");
  }
  if (std::find(names.begin(), names.end(), host) == names.end()) {
    return Status::InvalidArgument(
        "--host " + util::Quoted(host) + ": graph " + where + " declares no such host" +
        util::DidYouMean(host, names, "its hosts: " + util::Join(names)));
  }
  std::erase_if(graph.components,
                [&](const ComponentSpec& component) { return component.host != host; });
  std::erase_if(graph.hosts, [&](const HostSpec& declared) { return declared.name != host; });
  graph.name = (graph.name.empty() ? graph.file : graph.name) + "@" + host;
  return Status::Ok();
}

void SortByLocation(std::vector<Diagnostic>& diagnostics, const std::string& first_file) {
  const auto key = [&](const Diagnostic& diagnostic) {
    const std::string& file = diagnostic.where.file;
    const int group = file == first_file ? 0 : file == kCommandLine ? 2 : 1;
    return std::tuple<int, const std::string&, int>(group, file, diagnostic.where.line);
  };
  std::stable_sort(diagnostics.begin(), diagnostics.end(),
                   [&](const Diagnostic& a, const Diagnostic& b) { return key(a) < key(b); });
}

std::string CheckRate(double rate_hz) {
  // Written so that NaN fails too.
  if (rate_hz >= kMinRateHz && rate_hz <= kMaxRateHz) return "";
  return "rate " + FormatParameterValue(rate_hz) + " Hz is out of range [" +
         FormatParameterValue(kMinRateHz) + ", " + FormatParameterValue(kMaxRateHz) +
         "] Hz (a period from 1 us to 11.6 days)";
}

std::string CheckDomainId(std::int64_t domain_id) {
  if (domain_id >= 0 && domain_id <= kMaxDomainId) return "";
  return "domain " + std::to_string(domain_id) + " is out of range [0, " +
         std::to_string(kMaxDomainId) + "]";
}

std::string CheckPriority(std::int64_t priority) {
  if (priority >= 0 && priority <= kMaxPriority) return "";
  return "priority " + std::to_string(priority) + " is out of range [0, " +
         std::to_string(kMaxPriority) + "] (SCHED_FIFO 1..99; 0: normal scheduling)";
}

std::string CheckCpu(std::int64_t cpu) {
  if (cpu >= 0 && cpu <= std::numeric_limits<int>::max()) return "";
  return "CPU " + std::to_string(cpu) + " is not a CPU number (>= 0)";
}

std::vector<int> AvailableCpus() {
  // The mask must be as large as the kernel's; grow it until sched_getaffinity takes it.
  for (int count = CPU_SETSIZE; count <= (1 << 20); count *= 2) {
    cpu_set_t* set = CPU_ALLOC(count);
    const std::size_t size = CPU_ALLOC_SIZE(count);
    const bool read = sched_getaffinity(0, size, set) == 0;
    const int read_errno = errno;
    std::vector<int> cpus;
    for (int cpu = 0; read && cpu < count; ++cpu) {
      if (CPU_ISSET_S(cpu, size, set)) cpus.push_back(cpu);
    }
    CPU_FREE(set);
    if (read) return cpus;
    if (read_errno != EINVAL) break;
  }
  return {};
}

namespace {

// "0, 1", "0-7, 12": runs of three or more as ranges, as the kernel's CPU lists have them.
std::string FormatCpus(const std::vector<int>& cpus) {
  std::string text;
  for (std::size_t begin = 0; begin < cpus.size();) {
    std::size_t end = begin + 1;
    while (end < cpus.size() && cpus[end] == cpus[end - 1] + 1) ++end;
    const auto add = [&](const std::string& item) { text += (text.empty() ? "" : ", ") + item; };
    if (end - begin >= 3) {
      add(std::to_string(cpus[begin]) + "-" + std::to_string(cpus[end - 1]));
    } else {
      for (std::size_t i = begin; i < end; ++i) add(std::to_string(cpus[i]));
    }
    begin = end;
  }
  return text;
}

}  // namespace

std::string CheckCpusAvailable(const std::vector<int>& cpus, const std::vector<int>& available) {
  if (available.empty()) return "";
  std::vector<int> missing;
  for (const int cpu : cpus) {
    const bool known = std::binary_search(available.begin(), available.end(), cpu);
    if (!known && std::find(missing.begin(), missing.end(), cpu) == missing.end()) {
      missing.push_back(cpu);
    }
  }
  if (missing.empty()) return "";
  std::sort(missing.begin(), missing.end());
  return (missing.size() == 1 ? "CPU " : "CPUs ") + FormatCpus(missing) +
         (missing.size() == 1 ? " is" : " are") +
         " not available to this process; it may run on CPUs " + FormatCpus(available);
}

std::string CheckDepth(std::int64_t depth) {
  if (depth >= 1 && depth <= std::numeric_limits<int>::max()) return "";
  return "depth " + std::to_string(depth) + " is out of range [1, " +
         std::to_string(std::numeric_limits<int>::max()) + "]";
}

std::string CheckDeadline(TimeNs deadline_ns) {
  if (deadline_ns >= 0) return "";
  return "deadline " + FormatParameterValue(static_cast<double>(deadline_ns) / 1e6) +
         " ms is negative (0 means no deadline)";
}

std::string CheckStepTime(TimeNs time_ns) {
  constexpr TimeNs kHour = 3600 * kNsPerSecond;
  if (time_ns > 0 && time_ns <= kHour) return "";
  return FormatParameterValue(static_cast<double>(time_ns) / 1e6) +
         " ms is out of range (0, 3600000] ms";
}

}  // namespace plexus::graph
