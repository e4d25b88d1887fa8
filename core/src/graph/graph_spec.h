// The graph as written: what the XML (and --set overrides) say, with the source location of every
// element, before any check against component schemas. graph_xml.h reads it; validator.h checks
// and resolves it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "plexus/ports.h"
#include "plexus/status.h"
#include "plexus/time.h"
#include "util/dds_discovery.h"
#include "util/dds_security.h"

namespace plexus::graph {

struct SourceLocation {
  std::string file;  // path as given (or "command line")
  int line = 0;      // 1-based; 0 when not from a file
  // "file:line", or "file" when there is no line.
  std::string ToString() const;
};

// One problem found while loading or validating; a run never starts while any exists.
struct Diagnostic {
  SourceLocation where;
  std::string message;
  // "file:line: error: message"
  std::string ToString() const;
};

// Where command-line settings (--set) are reported.
inline constexpr const char* kCommandLine = "command line";

// Orders problems for reading: those in `first_file` first, then the other files by name, then the
// command line's; by line within a file, and as found within a line.
void SortByLocation(std::vector<Diagnostic>& diagnostics, const std::string& first_file);

struct ParameterSetting {
  std::string name;
  std::string value;  // as written; parsed against the schema by the validator
  SourceLocation where;
};

struct PortBinding {
  std::string port;
  std::string topic;
  PortDirection direction = PortDirection::kInput;
  SourceLocation where;
};

struct ComponentSpec {
  std::string name;
  std::string type;
  std::optional<double> rate_hz;  // overrides the component's default rate
  // Step budget and watchdog time; unset: from the period (component.h, "What the host
  // guarantees").
  std::optional<TimeNs> budget_ns;
  std::optional<TimeNs> watchdog_ns;
  std::vector<ParameterSetting> parameters;  // later settings of one name override earlier ones
  std::vector<PortBinding> bindings;
  // The <host> it runs on when the graph is run one host at a time (`plexus run --host`); empty:
  // not placed. From its own host attribute, else its nearest <include host=...>.
  std::string host;
  SourceLocation where;
};

// A named part of a partitioned graph: one process, usually on its own machine.
struct HostSpec {
  std::string name;
  SourceLocation where;
};

enum class Reliability { kReliable, kBestEffort };

struct QosSpec {
  Reliability reliability = Reliability::kReliable;
  int depth = 1;           // KEEP_LAST history depth, also the in-process ring size
  TimeNs deadline_ns = 0;  // 0: none
  // DDS liveliness lease (AUTOMATIC): a writer that falls silent for longer is lost; 0: none.
  TimeNs liveliness_ns = 0;
};

struct TopicSpec {
  std::string name;
  QosSpec qos;
  bool exported = true;  // carried over Fast DDS as well as in process
  SourceLocation where;
};

// What a component's fault does to the rest of the graph.
enum class FaultPolicySpec { kContinue, kStop };

struct ExecutorSpec {
  int priority = 0;       // SCHED_FIFO priority when > 0
  std::vector<int> cpus;  // CPU affinity; empty: any
  FaultPolicySpec on_fault = FaultPolicySpec::kContinue;
  SourceLocation where;
};

struct GraphSpec {
  std::string name;
  std::string file;      // the top-level file
  SourceLocation where;  // its <graph> element
  std::optional<int> domain_id;
  std::optional<std::uint64_t> seed;
  ExecutorSpec executor;
  internal::DiscoverySpec discovery;  // <discovery>; simple when absent
  // enclave="..." (util/dds_security.h): the DDS Security enclave; empty: not secured.
  std::string enclave;
  SourceLocation enclave_where;
  std::vector<ComponentSpec> components;
  std::vector<TopicSpec> topics;  // declared with <topic>; others get default QoS
  // Declared with <host>; empty: the graph is not partitioned.
  std::vector<HostSpec> hosts;
};

// Narrows `graph` to the components placed on `host` and to that <host>, for `plexus run GRAPH
// --host NAME`; its name
// becomes "NAME@HOST", which names its DDS participant, so the parts are told apart. Topics stay
// declared as they are: one a part writes and another reads has its writer here and its reader
// there, and an exported topic without a writer in the process is read from DDS. The graph is
// checked whole first (ValidateGraph), which refuses cross-host topics that cannot go over DDS.
// An error naming the declared hosts when `host` is not one of them.
Status SelectHost(GraphSpec& graph, const std::string& host);

// Limits of the values a graph holds. The XML loader reports a value beyond them at its attribute
// and keeps the default; the validator checks them again, for graphs built in code. Each Check
// returns one sentence saying why the value is unusable, or an empty string.
inline constexpr int kMaxDomainId = 232;  // the highest the RTPS default port mapping allows
inline constexpr int kMaxPriority = 99;   // SCHED_FIFO's range is 1..99; 0 keeps SCHED_OTHER
// Component rates (docs/graph-format.md): periods from 1 us, which the integer-nanosecond period
// holds to 0.05 %, to 1e6 s (11.6 days), far from the int64 nanosecond clock's 292 years.
inline constexpr double kMinRateHz = 1e-6;
inline constexpr double kMaxRateHz = 1e6;
std::string CheckRate(double rate_hz);
std::string CheckDomainId(std::int64_t domain_id);
std::string CheckPriority(std::int64_t priority);
std::string CheckCpu(std::int64_t cpu);
// The CPUs this process may run on (sched_getaffinity), ascending; empty when that is unknown.
std::vector<int> AvailableCpus();
// Which of `cpus` are not in `available` (empty: unknown, then none are reported), as a sentence
// naming the available ones; empty when all are.
std::string CheckCpusAvailable(const std::vector<int>& cpus, const std::vector<int>& available);
std::string CheckDepth(std::int64_t depth);
std::string CheckDeadline(TimeNs deadline_ns);
// A step budget or watchdog time: positive, at most an hour.
std::string CheckStepTime(TimeNs time_ns);

}  // namespace plexus::graph
