#include "graph/graph_spec.h"

#include <limits>

#include "plexus/parameters.h"

namespace plexus::graph {

std::string SourceLocation::ToString() const {
  if (line <= 0) return file;
  return file + ":" + std::to_string(line);
}

std::string Diagnostic::ToString() const { return where.ToString() + ": error: " + message; }

std::string CheckRate(double rate_hz) {
  // Written so that NaN fails too.
  if (rate_hz > 0 && rate_hz < std::numeric_limits<double>::infinity()) return "";
  return "rate " + FormatParameterValue(rate_hz) + " Hz is not a positive finite number";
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
