#include "cli/tool_options.h"

#include <fnmatch.h>
#include <signal.h>

#include <atomic>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "cli/graph_loading.h"
#include "monitor/dds_qos.h"
#include "runtime/plugin_loader.h"
#include "util/text_distance.h"

namespace plexus::cli {

const OptionSpec kDomainOption = {"domain", "N", "DDS domain id (default: $PLEXUS_DOMAIN, else 0)"};
const OptionSpec kTimeoutOption = {"timeout", "SECONDS", "stop after this long at most"};
const OptionSpec kExpectOption = {
    "expect", "CRITERION",
    "success criterion such as 'rate>=95' or 'writers==1'; exit code 1 when one fails", true};
const OptionSpec kIdlOption = {"idl", "FILE",
                               "IDL file defining types that their writers do not announce", true};

const OptionSpec kDiscoveryServerOption = {
    "discovery-server", "IP:PORT[;...]",
    "discover through these discovery servers (default: $ROS_DISCOVERY_SERVER)"};
const OptionSpec kStaticPeersOption = {
    "static-peers", "IP[;...]",
    "also announce to these machines, for networks without multicast (default: $ROS_STATIC_PEERS)"};

const OptionSpec kReaderReliabilityOption = {
    "reliability", "KIND", "read RELIABLE or BEST_EFFORT (default: what every writer offers)"};
const OptionSpec kReaderDurabilityOption = {
    "durability", "KIND", "read VOLATILE or TRANSIENT_LOCAL (default: what every writer offers)"};

namespace {

std::atomic<bool> stop_requested{false};

static_assert(std::atomic<bool>::is_always_lock_free, "set from a signal handler");

void OnStopSignal(int) {
  stop_requested.store(true);
  // The next one is not caught: a verb stuck in Fast DDS (acknowledgements) can still be ended.
  struct sigaction fallback {};
  fallback.sa_handler = SIG_DFL;
  sigaction(SIGINT, &fallback, nullptr);
  sigaction(SIGTERM, &fallback, nullptr);
}

}  // namespace

std::chrono::steady_clock::time_point ToolSettings::Deadline(
    std::chrono::steady_clock::duration fallback) const {
  return started + timeout.value_or(fallback);
}

Result<std::chrono::steady_clock::duration> ParseSeconds(const std::string& name,
                                                         const std::string& text) {
  const std::optional<double> seconds = ParseDouble(text);
  const double most = std::chrono::duration<double>(ToolSettings::kForever).count();
  if (!seconds || *seconds <= 0 || *seconds > most) {
    return Status::InvalidArgument(
        "--" + name + " needs a positive number of seconds up to a year, not \"" + text + "\"");
  }
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(*seconds));
}

Result<long long> ParseCount(const std::string& name, const std::string& text, long long minimum,
                             long long maximum) {
  const std::optional<long long> value = ParseInteger(text);
  if (!value || *value < minimum || *value > maximum) {
    return Status::InvalidArgument("--" + name + " needs an integer in [" +
                                   std::to_string(minimum) + ", " + std::to_string(maximum) +
                                   "], not \"" + text + "\"");
  }
  return *value;
}

namespace {

// An option, else its environment variable, as "--NAME" or "$VARIABLE" for the errors.
std::optional<std::pair<std::string, std::string>> OptionOrEnvironment(
    const ParsedArguments& arguments, const std::string& name, const char* variable) {
  if (auto text = arguments.Value(name)) return std::pair("--" + name, *text);
  const char* value = std::getenv(variable);
  if (value != nullptr && *value != '\0') return std::pair("$" + std::string(variable), value);
  return std::nullopt;
}

Result<internal::DiscoverySpec> ReadDiscoveryOptions(const ParsedArguments& arguments) {
  internal::DiscoverySpec discovery;
  const auto servers =
      OptionOrEnvironment(arguments, kDiscoveryServerOption.name, "ROS_DISCOVERY_SERVER");
  const auto peers = OptionOrEnvironment(arguments, kStaticPeersOption.name, "ROS_STATIC_PEERS");
  if (servers && peers) {
    return Status::InvalidArgument(servers->first + " and " + peers->first +
                                   " are two ways to discover; give one");
  }
  if (servers) {
    discovery.mode = internal::DiscoveryMode::kServer;
    if (std::string problem = internal::ParseDiscoveryServers(servers->second, discovery.servers);
        !problem.empty()) {
      return Status::InvalidArgument(servers->first + ": " + problem);
    }
  } else if (peers) {
    discovery.mode = internal::DiscoveryMode::kStatic;
    if (std::string problem = internal::ParseStaticPeers(peers->second, discovery.peers);
        !problem.empty()) {
      return Status::InvalidArgument(peers->first + ": " + problem);
    }
  }
  return discovery;
}

Result<ToolSettings> ReadToolSettings(const ParsedArguments& arguments, const std::string& verb,
                                      const std::vector<monitor::MetricSpec>& metrics) {
  ToolSettings settings;
  settings.started = std::chrono::steady_clock::now();
  PLEXUS_ASSIGN_OR_RETURN(settings.domain_id, ResolveDomainId(arguments));
  if (auto text = arguments.Value("timeout")) {
    PLEXUS_ASSIGN_OR_RETURN(settings.timeout, ParseSeconds("timeout", *text));
  }
  PLEXUS_ASSIGN_OR_RETURN(settings.expectations,
                          monitor::ParseExpectations(arguments.All("expect"), metrics, verb));
  settings.idl_files = arguments.All("idl");
  PLEXUS_ASSIGN_OR_RETURN(settings.discovery, ReadDiscoveryOptions(arguments));
  PLEXUS_ASSIGN_OR_RETURN(settings.security, ReadSecurity(arguments));
  return settings;
}

}  // namespace

Result<ToolInvocation> ParseToolArguments(const ToolVerb& verb,
                                          const std::vector<std::string>& argv) {
  std::vector<OptionSpec> options = verb.options;
  options.insert(options.end(),
                 {kDiscoveryServerOption, kStaticPeersOption, kEnclaveOption, kKeystoreOption});
  PLEXUS_ASSIGN_OR_RETURN(ParsedArguments arguments, ParseArguments(argv, options));
  if (arguments.help) {
    std::cout << FormatHelp(verb.usage, verb.description, options);
    return ToolInvocation{std::move(arguments), {}};
  }
  const std::size_t given = arguments.positionals.size();
  if (given < verb.min_positionals || given > verb.max_positionals) {
    return Status::InvalidArgument(
        (verb.max_positionals == 0
             ? verb.name + " takes no arguments, not \"" + arguments.positionals[0] + "\""
             : verb.name + " needs " + verb.positionals_wanted) +
        " (see plexus " + verb.name + " --help)");
  }
  PLEXUS_ASSIGN_OR_RETURN(ToolSettings settings,
                          ReadToolSettings(arguments, verb.name, verb.metrics));
  monitor::EndpointQos reader_qos;
  if (verb.reads) PLEXUS_RETURN_IF_ERROR(ApplyReaderQosOptions(arguments, reader_qos));
  return ToolInvocation{std::move(arguments), std::move(settings)};
}

Result<std::unique_ptr<monitor::DomainView>> OpenDomain(const ToolSettings& settings) {
  return monitor::DomainView::Create({.domain_id = settings.domain_id,
                                      .discovery = settings.discovery,
                                      .security = settings.security});
}

Result<monitor::TypeCatalog> LoadTypeCatalog(const ParsedArguments& arguments,
                                             const ToolSettings& settings) {
  // Loading the plugins registers their IDL; they stay loaded for the rest of the process.
  static internal::PluginCatalog plugins;
  if (Status loaded = LoadPlugins(arguments, plugins); !loaded.ok()) {
    return Status::InvalidArgument(loaded.message());  // a --plugin is an argument
  }
  return monitor::TypeCatalog::Load(settings.idl_files);
}

void InstallStopSignals() {
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  // Writes interrupted on other threads (stdout, the recording) resume instead of failing.
  action.sa_flags = SA_RESTART;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool StopRequested() { return stop_requested.load(); }

bool WaitUntil(std::chrono::steady_clock::time_point deadline, const std::function<bool()>& done,
               std::chrono::milliseconds poll) {
  while (!StopRequested()) {
    if (done && done()) return true;
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return true;
    std::this_thread::sleep_for(
        std::min<std::chrono::steady_clock::duration>(poll, deadline - now));
  }
  return false;
}

std::string Plural(std::size_t count, const std::string& word) {
  return std::to_string(count) + " " + word + (count == 1 ? "" : "s");
}

bool MatchesAny(const std::string& topic, const std::vector<std::string>& patterns) {
  for (const std::string& pattern : patterns) {
    if (fnmatch(pattern.c_str(), topic.c_str(), 0) == 0) return true;
  }
  return false;
}

std::string EndOfWait() { return StopRequested() ? "the stop signal" : "the timeout"; }

std::string WaitForReaders(const std::vector<const monitor::RawWriter*>& writers,
                           const std::vector<std::string>& topics, long long count,
                           std::chrono::steady_clock::time_point deadline) {
  auto lacking = [&] {
    std::vector<std::string> names;
    for (std::size_t i = 0; i < writers.size(); ++i) {
      if (writers[i]->counts().matched < count) names.push_back(util::Quoted(topics[i]));
    }
    return util::Join(names);
  };
  WaitUntil(deadline, [&] { return lacking().empty(); });
  const std::string names = lacking();
  if (names.empty()) return "";
  return "fewer than " + Plural(static_cast<std::size_t>(count), "reader") + " of " + names +
         " matched before " + EndOfWait();
}

std::string SkippedAmount(std::uint64_t bytes, std::optional<std::uint64_t> messages) {
  return Plural(bytes, "byte") + ", " +
         (messages ? Plural(*messages, "message") : std::string("messages unknown"));
}

void ReportSkipped(const std::string& path, const std::vector<monitor::McapSkipped>& skipped) {
  if (skipped.empty()) return;
  std::uint64_t bytes = 0;
  std::optional<std::uint64_t> messages = 0;
  std::size_t chunks = 0;
  for (const monitor::McapSkipped& part : skipped) {
    bytes += part.bytes;
    messages = messages && part.messages ? std::optional(*messages + *part.messages) : std::nullopt;
    if (part.in_chunk) ++chunks;
  }
  std::string what = chunks > 0 ? Plural(chunks, "damaged chunk") : "";
  if (chunks < skipped.size()) {
    what += (what.empty() ? "" : " and ") + Plural(skipped.size() - chunks, "damaged record");
  }
  std::fprintf(stderr, "plexus: skipped %s of %s (%s):\n", what.c_str(), path.c_str(),
               SkippedAmount(bytes, messages).c_str());
  for (const monitor::McapSkipped& part : skipped) {
    std::fprintf(stderr, "  at byte %llu, %s: %s\n", static_cast<unsigned long long>(part.offset),
                 SkippedAmount(part.bytes, part.messages).c_str(), part.error.c_str());
  }
}

std::string TopicSuggestion(const std::string& topic, const std::vector<std::string>& known) {
  if (known.empty()) return "";
  // A topic seen with readers only is no suggestion for itself.
  std::vector<std::string> others;
  for (const std::string& name : known) {
    if (name != topic) others.push_back(name);
  }
  return util::DidYouMean(topic, others, "topics seen: " + util::Join(known));
}

void ReportIncompatibleWriters(const monitor::RawReader& reader, const std::string& topic,
                               int& reported) {
  const monitor::MatchCounts counts = reader.counts();
  if (counts.incompatible_qos <= reported) return;
  std::fprintf(stderr,
               "plexus: a writer of \"%s\" offers QoS this reader does not match (%s): its samples "
               "do not arrive; `plexus topic info %s` says why, and --reliability or --durability "
               "choose what to read\n",
               topic.c_str(), counts.last_incompatible_policy.c_str(), topic.c_str());
  reported = counts.incompatible_qos;
}

Status ApplyReaderQosOptions(const ParsedArguments& arguments, monitor::EndpointQos& qos) {
  if (!arguments.Has("reliability") && !arguments.Has("durability")) return Status::Ok();
  // A reader needs no persistence service for these two; the stronger kinds would need one.
  if (auto durability = arguments.Value("durability")) {
    std::string upper = *durability;
    for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    if (upper != "VOLATILE" && upper != "TRANSIENT_LOCAL") {
      return Status::InvalidArgument("--durability: \"" + *durability +
                                     "\" is not one of VOLATILE, TRANSIENT_LOCAL (any case)");
    }
  }
  PLEXUS_ASSIGN_OR_RETURN(
      const monitor::EndpointQos chosen,
      monitor::QosFromOptions(
          arguments.Value("reliability").value_or(std::string(monitor::KindName(qos.reliability))),
          arguments.Value("durability").value_or(std::string(monitor::KindName(qos.durability))),
          "1"));
  qos.reliability = chosen.reliability;
  qos.durability = chosen.durability;
  return Status::Ok();
}

int ReportExpectations(const ToolSettings& settings,
                       const std::map<std::string, double>& measured) {
  const auto results = monitor::EvaluateExpectations(settings.expectations, measured);
  for (const monitor::ExpectationResult& result : results) {
    std::fprintf(stderr, "%s\n", result.sentence.c_str());
  }
  return monitor::AllPassed(results) ? kExitOk : kExitFailed;
}

bool ExpectationsMet(const ToolSettings& settings, const std::map<std::string, double>& measured) {
  for (const monitor::Expectation& expectation : settings.expectations) {
    if (expectation.comparison != monitor::Comparison::kGreaterEqual &&
        expectation.comparison != monitor::Comparison::kGreater) {
      return false;
    }
  }
  return !settings.expectations.empty() &&
         monitor::AllPassed(monitor::EvaluateExpectations(settings.expectations, measured));
}

}  // namespace plexus::cli
