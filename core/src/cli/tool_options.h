// What the DDS tool verbs share (topic, node, graph, record, play): their common options, the
// domain and the tool's participant, stopping on SIGINT/SIGTERM, the types they can decode, and
// `--expect` criteria turned into exit codes (cli/arguments.h; docs/tools.md):
//   0 every expectation held, 1 one failed (or the verb could not do its job), 2 DDS error,
//   3 bad arguments. Their failures are Statuses that Fail(status) turns into those codes.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/arguments.h"
#include "cli/graph_loading.h"  // Fail, kPluginOption
#include "monitor/domain_view.h"
#include "monitor/expectation.h"
#include "monitor/mcap.h"
#include "monitor/raw_endpoints.h"
#include "monitor/type_catalog.h"
#include "util/dds_discovery.h"

namespace plexus::cli {

extern const OptionSpec kDomainOption;
extern const OptionSpec kTimeoutOption;
extern const OptionSpec kExpectOption;
extern const OptionSpec kIdlOption;
// How the tool's participant finds the others (util/dds_discovery.h), given to every tool verb.
extern const OptionSpec kDiscoveryServerOption;
extern const OptionSpec kStaticPeersOption;

struct ToolSettings {
  int domain_id = 0;
  std::chrono::steady_clock::time_point started;  // when the settings were read
  // --timeout: the longest the verb runs, from `started`; nullopt: until its job is done or
  // SIGINT.
  std::optional<std::chrono::steady_clock::duration> timeout;
  std::vector<monitor::Expectation> expectations;
  std::vector<std::string> idl_files;
  internal::DiscoverySpec discovery;
  internal::SecuritySpec security;  // --enclave, --keystore

  // started + timeout, or started + `fallback` when no --timeout was given: the same instant
  // however often it is asked.
  std::chrono::steady_clock::time_point Deadline(
      std::chrono::steady_clock::duration fallback = kForever) const;
  // What "no end" is: a year, far enough and still safe to add to a time point.
  static constexpr std::chrono::steady_clock::duration kForever = std::chrono::hours(24 * 365);
};

// "--NAME" as a positive number of seconds, at most a year; kInvalidArgument otherwise.
Result<std::chrono::steady_clock::duration> ParseSeconds(const std::string& name,
                                                         const std::string& text);
// "--NAME" as an integer in [minimum, maximum]; kInvalidArgument otherwise.
Result<long long> ParseCount(const std::string& name, const std::string& text, long long minimum,
                             long long maximum);

// How long the verbs that only look (topic list and info, node list, graph) collect discovery by
// default. Discovery of an endpoint can take up to its participant's announcement period (3 s in
// Fast DDS 2.9) when the first exchange is missed; most take 0.1-0.2 s (docs/tools.md).
inline constexpr auto kDiscoveryWindow = std::chrono::seconds(3);

// A tool verb's command line, as its --help shows it.
struct ToolVerb {
  std::string name;         // "topic echo"
  std::string usage;        // "plexus topic echo TOPIC [options]"
  std::string description;  // what --help prints under the usage
  std::vector<OptionSpec> options;
  std::vector<monitor::MetricSpec> metrics;  // what --expect may name
  std::size_t min_positionals = 0;
  std::size_t max_positionals = 0;
  std::string positionals_wanted;  // "one TOPIC", for the error when they are not given
  // It reads samples and takes kReaderReliabilityOption/kReaderDurabilityOption: their values
  // are checked with the other arguments, before any DDS entity exists.
  bool reads = false;
};

struct ToolInvocation {
  ParsedArguments arguments;
  ToolSettings settings;
};

// Parses a verb's arguments and its common options: --domain (else $PLEXUS_DOMAIN, else 0),
// --timeout, --expect (checked against the verb's metrics), --idl, and --discovery-server (else
// $ROS_DISCOVERY_SERVER) or --static-peers (else $ROS_STATIC_PEERS), which every verb takes;
// kInvalidArgument naming a bad one. With --help it prints the help and returns arguments.help set:
// the verb is done.
Result<ToolInvocation> ParseToolArguments(const ToolVerb& verb,
                                          const std::vector<std::string>& argv);

// The tool's participant, or kUnavailable.
Result<std::unique_ptr<monitor::DomainView>> OpenDomain(const ToolSettings& settings);

// Types known to this process: libplexus', every plugin's on the search path, and --idl files;
// kInvalidArgument for a bad --idl file or a refused --plugin.
Result<monitor::TypeCatalog> LoadTypeCatalog(const ParsedArguments& arguments,
                                             const ToolSettings& settings);

// SIGINT and SIGTERM end the verb's wait instead of the process, so that it can finish its
// output (record closes its file, hz prints its last window); a second one ends the process.
void InstallStopSignals();
bool StopRequested();
// Sleeps until `deadline`, a stop signal or `done()`, checking every `poll`; true unless stopped
// by a signal.
bool WaitUntil(std::chrono::steady_clock::time_point deadline,
               const std::function<bool()>& done = nullptr,
               std::chrono::milliseconds poll = std::chrono::milliseconds(20));

// "1 topic", "2 topics".
std::string Plural(std::size_t count, const std::string& word);

// How long the verbs that wait for a writer (echo, hz, bw, delay, record) stay silent before
// saying what they wait for: a misspelt or ROS-style "/name" otherwise just prints nothing.
inline constexpr auto kSilenceBeforeWaitingNotice = std::chrono::seconds(1);
// What follows the name of a topic that has no writer: "; did you mean "setpoint"? topics seen:
// command, setpoint" (the nearest other topic of `known`, as a typo or a ROS-style leading "/"
// makes), or "" when `known` is empty.
std::string TopicSuggestion(const std::string& topic, const std::vector<std::string>& known);

// Whether `topic` matches one of the shell patterns (fnmatch: "imu/*", "plant_?").
bool MatchesAny(const std::string& topic, const std::vector<std::string>& patterns);

// "the stop signal" or "the timeout": what ended a wait that fell short.
std::string EndOfWait();

// Waits until each writer (of topics[i]) has `count` matched readers, `deadline` or a stop
// signal. "" when they have; else what was missing: "fewer than 2 readers of "a", "b" matched
// before the timeout".
std::string WaitForReaders(const std::vector<const monitor::RawWriter*>& writers,
                           const std::vector<std::string>& topics, long long count,
                           std::chrono::steady_clock::time_point deadline);

// What record info and play --skip-damaged say of the damaged parts of a recording: "8212
// bytes, 312 messages" (or "messages unknown"), and play's report on stderr: the total, then
// each part with its offset.
std::string SkippedAmount(std::uint64_t bytes, std::optional<std::uint64_t> messages);
void ReportSkipped(const std::string& path, const std::vector<monitor::McapSkipped>& skipped);

// Says, once per new refusal, that a writer of `topic` offers QoS that `reader` does not match
// (its samples do not arrive), as ros2 topic echo does; `reported` counts the refusals said.
void ReportIncompatibleWriters(const monitor::RawReader& reader, const std::string& topic,
                               int& reported);

// --reliability and --durability of the verbs that read: what to ask for instead of what every
// writer offers.
extern const OptionSpec kReaderReliabilityOption;
extern const OptionSpec kReaderDurabilityOption;
// Applies them to `qos`; kInvalidArgument on a bad value.
Status ApplyReaderQosOptions(const ParsedArguments& arguments, monitor::EndpointQos& qos);

// Evaluates the expectations against what was measured, prints one line each on stderr, and
// returns kExitOk or kExitFailed.
int ReportExpectations(const ToolSettings& settings, const std::map<std::string, double>& measured);

// True when the verbs that only look may stop discovering: every expectation holds and is a
// lower bound (>=, >), which more discovery cannot undo. `writers==1` or `mismatched==0` also
// hold for a graph not yet discovered, so they always get the whole window.
bool ExpectationsMet(const ToolSettings& settings, const std::map<std::string, double>& measured);

}  // namespace plexus::cli
