// plexus topic list | info | echo | hz | bw | delay | pub: the ros2 topic verbs, on any DDS
// application of the domain (docs/tools.md).
#include <time.h>

#include <cstdio>
#include <iostream>
#include <mutex>
#include <set>

#include "cli/commands.h"
#include "cli/tool_options.h"
#include "monitor/dds_qos.h"
#include "monitor/qos_match.h"
#include "monitor/raw_endpoints.h"
#include "monitor/topic_statistics.h"
#include "monitor/type_discovery.h"
#include "reflect/cdr_decoder.h"
#include "reflect/fields.h"
#include "reflect/key_hash.h"
#include "reflect/value_text.h"

namespace plexus::cli {

namespace {

using monitor::DomainSnapshot;
using monitor::EndpointInfo;
using monitor::EndpointKind;
using Clock = std::chrono::steady_clock;

monitor::Role RoleOf(const EndpointInfo& endpoint) {
  return endpoint.kind == EndpointKind::kWriter ? monitor::Role::kWriter : monitor::Role::kReader;
}

// "plexus/closed_loop (pid 1234 on robot)": who owns an endpoint.
std::string Owner(const DomainSnapshot& graph, const EndpointInfo& endpoint) {
  const monitor::ParticipantInfo* participant =
      graph.FindParticipant(endpoint.participant_guid_prefix);
  if (participant == nullptr) return "participant " + endpoint.participant_guid_prefix;
  std::string text = participant->name.empty() ? participant->guid_prefix : participant->name;
  std::string where;
  if (participant->pid != 0) where = "pid " + std::to_string(participant->pid);
  if (!participant->host.empty()) where += (where.empty() ? "on " : " on ") + participant->host;
  if (!where.empty()) text += " (" + where + ")";
  return text;
}

int TopicList(const std::vector<std::string>& argv) {
  const ToolVerb verb = {
      .name = "topic list",
      .usage = "plexus topic list [-v] [options]",
      .description =
          "Lists the topics of the domain with their types and how many writers and "
          "readers each has.\nDiscovery runs for --timeout (default 3 s), or until "
          "every --expect (a lower bound) holds.",
      .options = {{"verbose", "", "also every endpoint: its participant, process, host and QoS",
                   false, 'v'},
                  kDomainOption,
                  kTimeoutOption,
                  kExpectOption},
      .metrics = {{"topics", "", "topics with at least one endpoint"}}};
  auto invocation = ParseToolArguments(verb, argv);
  if (!invocation.ok()) return Fail(invocation.status());
  if (invocation->arguments.help) return kExitOk;
  const ParsedArguments& arguments = invocation->arguments;
  const ToolSettings& settings = invocation->settings;
  auto opened = OpenDomain(settings);
  if (!opened.ok()) return Fail(opened.status());
  const std::unique_ptr<monitor::DomainView> view = *std::move(opened);
  InstallStopSignals();
  auto measure = [](const DomainSnapshot& graph) {
    return std::map<std::string, double>{{"topics", static_cast<double>(graph.Topics().size())}};
  };
  const DomainSnapshot graph = view->WaitUntil(
      [&](const DomainSnapshot& g) {
        return StopRequested() || ExpectationsMet(settings, measure(g));
      },
      settings.Deadline(kDiscoveryWindow));

  const bool verbose = arguments.Has("verbose");
  for (const std::string& topic : graph.Topics()) {
    const auto writers = graph.WritersOf(topic);
    const auto readers = graph.ReadersOf(topic);
    std::set<std::string> types;
    for (const auto* endpoint : writers) types.insert(endpoint->type_name);
    for (const auto* endpoint : readers) types.insert(endpoint->type_name);
    std::string type_text;
    for (const std::string& type : types) type_text += (type_text.empty() ? "" : " | ") + type;
    std::printf("%s [%s] %s, %s\n", topic.c_str(), type_text.c_str(),
                Plural(writers.size(), "writer").c_str(), Plural(readers.size(), "reader").c_str());
    if (!verbose) continue;
    for (const auto* list : {&writers, &readers}) {
      for (const EndpointInfo* endpoint : *list) {
        std::printf("    %s %s of %s\n      %s\n",
                    endpoint->kind == EndpointKind::kWriter ? "writer" : "reader",
                    endpoint->guid.c_str(), Owner(graph, *endpoint).c_str(),
                    monitor::DescribeQos(endpoint->qos, RoleOf(*endpoint)).c_str());
      }
    }
  }
  return ReportExpectations(settings, measure(graph));
}

int TopicInfo(const std::vector<std::string>& argv) {
  const ToolVerb verb = {
      .name = "topic info",
      .usage = "plexus topic info TOPIC [options]",
      .description =
          "Every writer and reader of TOPIC with its QoS, and for each writer-reader pair a "
          "verdict per QoS\npolicy that says why the pair does not match. Discovery runs for "
          "--timeout (default 3 s),\nor until every --expect (a lower bound) holds.",
      .options = {kDomainOption, kTimeoutOption, kExpectOption},
      .metrics = {{"writers", "", "writers of the topic"},
                  {"readers", "", "readers of the topic"},
                  {"matched", "", "writer-reader pairs whose QoS match"},
                  {"mismatched", "", "writer-reader pairs that cannot match"}},
      .min_positionals = 1,
      .max_positionals = 1,
      .positionals_wanted = "one TOPIC"};
  auto invocation = ParseToolArguments(verb, argv);
  if (!invocation.ok()) return Fail(invocation.status());
  if (invocation->arguments.help) return kExitOk;
  const ParsedArguments& arguments = invocation->arguments;
  const ToolSettings& settings = invocation->settings;
  const std::string topic = arguments.positionals[0];
  auto opened = OpenDomain(settings);
  if (!opened.ok()) return Fail(opened.status());
  const std::unique_ptr<monitor::DomainView> view = *std::move(opened);
  InstallStopSignals();

  auto measure = [&](const DomainSnapshot& graph) {
    std::map<std::string, double> measured;
    const auto writers = graph.WritersOf(topic);
    const auto readers = graph.ReadersOf(topic);
    int matched = 0, mismatched = 0;
    for (const auto* writer : writers) {
      for (const auto* reader : readers) {
        (monitor::AnalyzeMatch(writer->qos, reader->qos).matched() ? matched : mismatched)++;
      }
    }
    measured["writers"] = static_cast<double>(writers.size());
    measured["readers"] = static_cast<double>(readers.size());
    measured["matched"] = matched;
    measured["mismatched"] = mismatched;
    return measured;
  };
  const DomainSnapshot graph = view->WaitUntil(
      [&](const DomainSnapshot& g) {
        return StopRequested() || ExpectationsMet(settings, measure(g));
      },
      settings.Deadline(kDiscoveryWindow));

  const auto writers = graph.WritersOf(topic);
  const auto readers = graph.ReadersOf(topic);
  std::printf("topic %s: %s, %s\n", topic.c_str(), Plural(writers.size(), "writer").c_str(),
              Plural(readers.size(), "reader").c_str());
  if (writers.empty() && readers.empty()) {
    std::fprintf(stderr, "plexus: no endpoint of topic \"%s\" on domain %d%s\n", topic.c_str(),
                 settings.domain_id, TopicSuggestion(topic, graph.Topics()).c_str());
  }
  for (const auto* list : {&writers, &readers}) {
    for (const EndpointInfo* endpoint : *list) {
      std::printf("  %s %s [%s]\n    of %s\n    %s\n",
                  endpoint->kind == EndpointKind::kWriter ? "writer" : "reader",
                  endpoint->guid.c_str(), endpoint->type_name.c_str(),
                  Owner(graph, *endpoint).c_str(),
                  monitor::DescribeQos(endpoint->qos, RoleOf(*endpoint)).c_str());
    }
  }
  if (!writers.empty() && !readers.empty()) std::printf("matches:\n");
  for (const EndpointInfo* writer : writers) {
    for (const EndpointInfo* reader : readers) {
      const monitor::MatchAnalysis analysis = monitor::AnalyzeMatch(writer->qos, reader->qos);
      std::printf("  writer %s -> reader %s: %s\n", writer->guid.c_str(), reader->guid.c_str(),
                  analysis.matched() ? "match" : "NO MATCH");
      for (const monitor::MatchRow& row : analysis.rows) {
        // Discovery does not carry history settings: a row of them would show defaults.
        if (row.policy == monitor::Policy::kHistory) continue;
        std::printf("    %-12s offered %-28s requested %-28s %s\n",
                    std::string(monitor::PolicyName(row.policy)).c_str(), row.offered.c_str(),
                    row.requested.c_str(), row.ok ? "ok" : "MISMATCH");
        if (!row.ok) std::printf("      %s\n", row.explanation.c_str());
      }
    }
  }
  return ReportExpectations(settings, measure(graph));
}

// The field at `path` when it is an unsigned 64-bit integer, as a Plexus header's stamp_ns and
// seq are; nullopt for types that have no such field (or one of another type).
std::optional<reflect::FieldPath> UnsignedField(const reflect::Type& type, const char* path) {
  auto resolved = reflect::ResolveFieldPath(type, path);
  if (!resolved.ok() || resolved->type->kind != reflect::TypeKind::kPrimitive ||
      resolved->type->primitive != reflect::Primitive::kUInt64) {
    return std::nullopt;
  }
  return std::move(*resolved);
}

// What echo, hz, bw and delay share: find the topic's writers, read it with QoS every writer can
// match, and stop on -n, --duration, --timeout or a signal.
struct Subscription {
  std::unique_ptr<monitor::DomainView> view;
  std::string topic;
  std::string type_name;
  bool keyed = false;
  monitor::EndpointQos qos;
};

// Waits for the topic's writers and picks the reader QoS. kNotFound when no writer appeared, after
// each expectation has said it could not be measured.
Result<Subscription> Subscribe(const ParsedArguments& arguments, const ToolSettings& settings,
                               const std::string& topic) {
  Subscription subscription;
  subscription.topic = topic;
  PLEXUS_ASSIGN_OR_RETURN(subscription.view, OpenDomain(settings));
  auto writer_seen = [&](const DomainSnapshot& g) {
    return StopRequested() || !g.WritersOf(topic).empty();
  };
  DomainSnapshot graph = subscription.view->WaitUntil(
      writer_seen, std::min(settings.Deadline(), Clock::now() + kSilenceBeforeWaitingNotice));
  if (!writer_seen(graph) && Clock::now() < settings.Deadline()) {
    std::fprintf(stderr, "plexus: waiting for a writer on topic \"%s\" (domain %d)...%s\n",
                 topic.c_str(), settings.domain_id, TopicSuggestion(topic, graph.Topics()).c_str());
    graph = subscription.view->WaitUntil(writer_seen, settings.Deadline());
  }
  const auto writers = graph.WritersOf(topic);
  if (writers.empty()) {
    ReportExpectations(settings, {});
    return Status::NotFound("no writer of topic \"" + topic + "\" appeared on domain " +
                            std::to_string(settings.domain_id) +
                            TopicSuggestion(topic, graph.Topics()));
  }
  subscription.type_name = writers.front()->type_name;
  subscription.keyed = writers.front()->keyed;
  std::vector<monitor::EndpointQos> offered;
  for (const EndpointInfo* writer : writers) {
    if (writer->type_name != subscription.type_name) {
      std::fprintf(stderr, "plexus: topic \"%s\" has writers of two types, %s and %s; reading %s\n",
                   topic.c_str(), subscription.type_name.c_str(), writer->type_name.c_str(),
                   subscription.type_name.c_str());
      continue;
    }
    offered.push_back(writer->qos);
  }
  std::string note;
  subscription.qos = monitor::ReaderQosFor(offered, note);
  // Samples are taken as they arrive; KEEP_ALL keeps those that a reliable repair or a late
  // joiner's history delivers in a burst.
  subscription.qos.history = monitor::History::kKeepAll;
  PLEXUS_RETURN_IF_ERROR(ApplyReaderQosOptions(arguments, subscription.qos));
  if (!note.empty() && !arguments.Has("reliability") && !arguments.Has("durability")) {
    std::fprintf(stderr, "plexus: %s\n", note.c_str());
  }
  return subscription;
}

// The type of a subscribed topic: a Plexus type, an --idl one, or one its writers announce;
// kNotFound saying why there is none.
Result<const reflect::Type*> ResolveType(const monitor::TypeCatalog& catalog,
                                         Subscription& subscription, const ToolSettings& settings) {
  if (const reflect::Type* type = catalog.Find(subscription.type_name)) return type;
  const auto discovery_deadline =
      std::min(settings.Deadline(std::chrono::seconds(3)), Clock::now() + std::chrono::seconds(3));
  if (const reflect::Type* type =
          subscription.view->types().WaitFor(subscription.type_name, discovery_deadline)) {
    return type;
  }
  return Status::NotFound(
      "cannot decode topic \"" + subscription.topic + "\": its type " + subscription.type_name +
      " is not a Plexus type, no --idl file defines it, and " +
      subscription.view->types().WhyUnavailable(subscription.type_name) +
      (subscription.keyed
           ? ". The topic is keyed, so every verb needs its type (for the instance keys)."
           : ". `plexus topic hz`, `bw` and `record` work without the type."));
}

struct EchoOptions {
  std::optional<long long> wanted;   // --once, --count; nullopt: until stopped
  std::optional<std::string> field;  // --field's path, resolved once the type is known
  bool json = false;
  reflect::TextOptions text;  // --flow, --truncate-length
};

ToolVerb EchoVerb() {
  return {.name = "topic echo",
          .usage = "plexus topic echo TOPIC [options]",
          .description =
              "Prints the samples of TOPIC as YAML (or JSON Lines with --json), decoded with the "
              "type its writers\nname: a Plexus type, one from an --idl file, or one the writers "
              "announce (type discovery).\nRuns until -n/--once samples, --timeout or SIGINT.",
          .options = {{"once", "", "print one sample, then exit"},
                      {"count", "N", "print N samples, then exit", false, 'n'},
                      {"field", "PATH", "print only this field (header.stamp_ns, values[2], ...)"},
                      {"json", "", "one JSON object per line instead of YAML"},
                      {"flow", "", "YAML lists on one line: [1, 2, 3]"},
                      {"truncate-length", "N", "shorten strings and sequences longer than N"},
                      kReaderReliabilityOption,
                      kReaderDurabilityOption,
                      kDomainOption,
                      kTimeoutOption,
                      kExpectOption,
                      kIdlOption,
                      kPluginOption},
          .metrics = {{"samples", "", "samples received"}},
          .min_positionals = 1,
          .max_positionals = 1,
          .positionals_wanted = "one TOPIC",
          .reads = true};
}

// The options topic echo adds to the common ones; kInvalidArgument naming a bad one.
Result<EchoOptions> ParseEchoOptions(const ParsedArguments& arguments) {
  EchoOptions options;
  if (arguments.Has("once")) options.wanted = 1;
  if (auto text = arguments.Value("count")) {
    PLEXUS_ASSIGN_OR_RETURN(options.wanted, ParseCount("count", *text, 1, 1'000'000'000));
  }
  options.field = arguments.Value("field");
  options.json = arguments.Has("json");
  options.text.flow_lists = arguments.Has("flow");
  if (auto text = arguments.Value("truncate-length")) {
    PLEXUS_ASSIGN_OR_RETURN(const long long length,
                            ParseCount("truncate-length", *text, 1, 1'000'000'000));
    options.text.truncate_length = static_cast<std::size_t>(length);
  }
  return options;
}

// Prints the samples the reader's thread hands it, until the wanted number.
class EchoPrinter {
 public:
  EchoPrinter(const EchoOptions& options, const reflect::Type& type,
              std::optional<reflect::FieldPath> field)
      : options_(options), type_(type), field_(std::move(field)) {}

  void Print(const monitor::RawSample& sample) {
    std::lock_guard lock(mutex_);
    if (DoneLocked()) return;
    Result<reflect::Value> value = reflect::DecodeSample(type_, sample.payload);
    if (!value.ok()) {
      std::fprintf(stderr, "plexus: sample %llu from writer %s: %s\n",
                   static_cast<unsigned long long>(sample.writer_sequence),
                   sample.writer_guid.c_str(), value.message().c_str());
      return;
    }
    const reflect::Type* shown_type = &type_;
    const reflect::Value* shown = &*value;
    if (field_) {
      auto selected = reflect::SelectField(*value, *field_);
      if (!selected.ok()) {
        std::fprintf(stderr, "plexus: %s\n", selected.message().c_str());
        return;
      }
      shown = *selected;
      shown_type = field_->type;
    }
    const std::string text =
        options_.json ? reflect::FormatJson(*shown_type, *shown) + "\n"
                      : reflect::FormatYaml(*shown_type, *shown, options_.text) + "---\n";
    std::fwrite(text.data(), 1, text.size(), stdout);
    std::fflush(stdout);
    ++printed_;
  }

  bool Done() {
    std::lock_guard lock(mutex_);
    return DoneLocked();
  }

  long long printed() {
    std::lock_guard lock(mutex_);
    return printed_;
  }

 private:
  bool DoneLocked() const { return options_.wanted && printed_ >= *options_.wanted; }

  const EchoOptions& options_;
  const reflect::Type& type_;
  const std::optional<reflect::FieldPath> field_;
  std::mutex mutex_;
  long long printed_ = 0;
};

// What echo, hz, bw and delay start with: the type catalog, the stop signals (so that Ctrl-C
// ends the wait for writers), then the subscription.
struct Reading {
  monitor::TypeCatalog catalog;
  Subscription subscription;
};
Result<Reading> StartReading(const ToolInvocation& invocation) {
  PLEXUS_ASSIGN_OR_RETURN(monitor::TypeCatalog catalog,
                          LoadTypeCatalog(invocation.arguments, invocation.settings));
  InstallStopSignals();
  PLEXUS_ASSIGN_OR_RETURN(
      Subscription subscription,
      Subscribe(invocation.arguments, invocation.settings, invocation.arguments.positionals[0]));
  return Reading{std::move(catalog), std::move(subscription)};
}

int RunEcho(const ToolInvocation& invocation, const EchoOptions& options) {
  const ToolSettings& settings = invocation.settings;
  auto reading = StartReading(invocation);
  if (!reading.ok()) return Fail(reading.status());
  const monitor::TypeCatalog& catalog = reading->catalog;
  Subscription& subscription = reading->subscription;
  auto resolved_type = ResolveType(catalog, subscription, settings);
  if (!resolved_type.ok()) return Fail(resolved_type.status());
  const reflect::Type* type = *resolved_type;
  std::optional<reflect::FieldPath> field;
  if (options.field) {
    auto resolved = reflect::ResolveFieldPath(*type, *options.field);
    if (!resolved.ok()) return Fail(kExitBadArguments, "--field: " + resolved.message());
    field = std::move(*resolved);
  }

  EchoPrinter printer(options, *type, std::move(field));
  auto reader = monitor::RawReader::Create(
      *subscription.view, subscription.topic, subscription.type_name, subscription.keyed, type,
      subscription.qos, [&](const monitor::RawSample& sample) { printer.Print(sample); });
  if (!reader.ok()) return Fail(kExitDdsError, reader.message());
  int incompatible_reported = 0;
  WaitUntil(settings.Deadline(), [&] {
    ReportIncompatibleWriters(**reader, subscription.topic, incompatible_reported);
    return printer.Done();
  });
  reader->reset();
  const long long printed = printer.printed();
  std::map<std::string, double> measured = {{"samples", static_cast<double>(printed)}};
  int exit_code = kExitOk;
  if (options.wanted && printed < *options.wanted) {
    std::fprintf(stderr, "plexus: received %lld of %lld samples of \"%s\" before %s\n", printed,
                 *options.wanted, subscription.topic.c_str(), EndOfWait().c_str());
    exit_code = kExitFailed;
  }
  const int expected = ReportExpectations(settings, measured);
  return exit_code != kExitOk ? exit_code : expected;
}

int TopicEcho(const std::vector<std::string>& argv) {
  auto invocation = ParseToolArguments(EchoVerb(), argv);
  if (!invocation.ok()) return Fail(invocation.status());
  if (invocation->arguments.help) return kExitOk;
  auto options = ParseEchoOptions(invocation->arguments);
  if (!options.ok()) return Fail(options.status());
  return RunEcho(*invocation, *options);
}

// topic hz, bw and delay: a window of measurements printed every second, and once at the end.
enum class Measure { kRate, kBandwidth, kDelay };

struct MeasureOptions {
  Measure measure = Measure::kRate;
  std::size_t window = 10000;               // samples the statistics cover
  std::optional<Clock::duration> duration;  // from the first sample
};

ToolVerb MeasureVerb(Measure measure) {
  const char* name = measure == Measure::kRate        ? "hz"
                     : measure == Measure::kBandwidth ? "bw"
                                                      : "delay";
  const char* description =
      measure == Measure::kRate
          ? "The rate of TOPIC: mean, min, max and standard deviation of the period between "
            "samples. Needs no type\n(but a keyed topic's)."
      : measure == Measure::kBandwidth
          ? "The bandwidth of TOPIC: serialized bytes per second and message sizes. Needs no "
            "type\n(but a keyed topic's)."
          : "The delay of TOPIC from each sample's header.stamp_ns (Plexus types; else the "
            "writer's\nDDS source timestamp) to its receipt here, on the realtime clock.";
  return {
      .name = std::string("topic ") + name,
      .usage = std::string("plexus topic ") + name + " TOPIC [options]",
      .description = std::string(description) +
                     "\nPrints every second until --duration, --timeout or SIGINT, then once "
                     "more for the whole window.\nWithout samples it waits for them: "
                     "--timeout bounds the run.",
      .options = {{"window", "N", "measure over the last N samples (default 10000)", false, 'w'},
                  {"duration", "SECONDS",
                   "measure this long from the first sample, print once and exit"},
                  kReaderReliabilityOption,
                  kDomainOption,
                  kTimeoutOption,
                  kExpectOption,
                  kIdlOption,
                  kPluginOption},
      .metrics = measure == Measure::kRate        ? monitor::RateMetricSpecs()
                 : measure == Measure::kBandwidth ? monitor::BandwidthMetricSpecs()
                                                  : monitor::DelayMetricSpecs(),
      .min_positionals = 1,
      .max_positionals = 1,
      .positionals_wanted = "one TOPIC",
      .reads = true};
}

// The options hz, bw and delay add to the common ones; kInvalidArgument naming a bad one.
Result<MeasureOptions> ParseMeasureOptions(const ParsedArguments& arguments, Measure measure) {
  MeasureOptions options{.measure = measure};
  if (auto text = arguments.Value("window")) {
    PLEXUS_ASSIGN_OR_RETURN(const long long window, ParseCount("window", *text, 2, 10'000'000));
    options.window = static_cast<std::size_t>(window);
  }
  if (auto text = arguments.Value("duration")) {
    PLEXUS_ASSIGN_OR_RETURN(options.duration, ParseSeconds("duration", *text));
  }
  return options;
}

// The window of one measure, fed from the reader's thread and reported from the verb's.
class MeasureWindow {
 public:
  // `type` and `stamp_field` only for delay from a header.stamp_ns (else the DDS source stamp).
  MeasureWindow(const MeasureOptions& options, const reflect::Type* type,
                std::optional<reflect::FieldPath> stamp_field)
      : measure_(options.measure),
        type_(type),
        stamp_field_(std::move(stamp_field)),
        rate_(options.window),
        bandwidth_(options.window),
        delay_(options.window) {}

  void Add(const monitor::RawSample& sample) {
    const std::int64_t now =
        std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
            .count();
    std::lock_guard lock(mutex_);
    if (!first_sample_) first_sample_ = Clock::now();
    switch (measure_) {
      case Measure::kRate:
        rate_.Add(now);
        break;
      case Measure::kBandwidth:
        bandwidth_.Add(now, sample.payload.size());
        break;
      case Measure::kDelay: {
        std::int64_t stamp = sample.source_ns;
        if (stamp_field_) {
          auto value = reflect::DecodeSample(*type_, sample.payload);
          if (!value.ok()) {
            std::fprintf(stderr, "plexus: %s\n", value.message().c_str());
            return;
          }
          auto selected = reflect::SelectField(*value, *stamp_field_);
          if (selected.ok()) {
            stamp = static_cast<std::int64_t>(std::get<std::uint64_t>((*selected)->data));
          }
        }
        delay_.Add(stamp, monitor::RealtimeNs());
        break;
      }
    }
  }

  std::optional<Clock::time_point> first_sample() {
    std::lock_guard lock(mutex_);
    return first_sample_;
  }

  std::string Report() {
    std::lock_guard lock(mutex_);
    switch (measure_) {
      case Measure::kRate:
        return monitor::FormatRate(rate_.Report());
      case Measure::kBandwidth:
        return monitor::FormatBandwidth(bandwidth_.Report());
      case Measure::kDelay:
        return monitor::FormatDelay(delay_.Report());
    }
    return std::string();
  }

  std::map<std::string, double> Metrics() {
    std::lock_guard lock(mutex_);
    return measure_ == Measure::kRate        ? monitor::Metrics(rate_.Report())
           : measure_ == Measure::kBandwidth ? monitor::Metrics(bandwidth_.Report())
                                             : monitor::Metrics(delay_.Report());
  }

 private:
  const Measure measure_;
  const reflect::Type* type_;
  const std::optional<reflect::FieldPath> stamp_field_;
  std::mutex mutex_;
  std::optional<Clock::time_point> first_sample_;
  monitor::RateWindow rate_;
  monitor::BandwidthWindow bandwidth_;
  monitor::DelayWindow delay_;
};

int RunMeasure(const ToolInvocation& invocation, const MeasureOptions& options) {
  const ToolSettings& settings = invocation.settings;
  auto reading = StartReading(invocation);
  if (!reading.ok()) return Fail(reading.status());
  const monitor::TypeCatalog& catalog = reading->catalog;
  Subscription& subscription = reading->subscription;

  // The type is needed by delay, for the stamp (types with a Plexus header carry it; others use
  // the DDS stamp), and to read a keyed topic at all (its instance keys).
  const bool delay = options.measure == Measure::kDelay;
  std::optional<reflect::FieldPath> stamp_field;
  const reflect::Type* type = nullptr;
  if (delay || subscription.keyed) {
    auto resolved = ResolveType(catalog, subscription, settings);
    if (resolved.ok()) {
      type = *resolved;
    } else if (subscription.keyed) {
      return Fail(resolved.status());
    }
  }
  if (delay) {
    if (type != nullptr) stamp_field = UnsignedField(*type, "header.stamp_ns");
    if (!stamp_field) {
      std::fprintf(stderr,
                   "plexus: %s has no header.stamp_ns (unsigned long long); measuring from the "
                   "writer's DDS source timestamp instead\n",
                   subscription.type_name.c_str());
    }
  }
  MeasureWindow window(options, type, std::move(stamp_field));
  // Measured from now on: what writers kept for late joiners would arrive as one burst and skew
  // every statistic of the window (hence no --durability here).
  subscription.qos.durability = monitor::Durability::kVolatile;
  auto reader = monitor::RawReader::Create(
      *subscription.view, subscription.topic, subscription.type_name, subscription.keyed, type,
      subscription.qos, [&](const monitor::RawSample& sample) { window.Add(sample); });
  if (!reader.ok()) return Fail(kExitDdsError, reader.message());

  // --duration counts from the first sample, so that discovery and matching (up to a few
  // seconds: docs/tools.md) do not eat into the measurement; --timeout bounds the whole run.
  const Clock::time_point deadline = settings.Deadline();
  auto end = [&] {
    const std::optional<Clock::time_point> first = window.first_sample();
    if (!options.duration || !first) return deadline;
    return std::min(deadline, *first + *options.duration);
  };
  // With --duration the window is printed once, at the end; else every second as ros2 does.
  int incompatible_reported = 0;
  while (Clock::now() < end() && !StopRequested()) {
    const auto next = std::min(end(), Clock::now() + std::chrono::seconds(1));
    const bool running = WaitUntil(next, [&] {
      ReportIncompatibleWriters(**reader, subscription.topic, incompatible_reported);
      return Clock::now() >= end();
    });
    if (!running) break;
    if (!options.duration && Clock::now() < end()) std::printf("%s\n", window.Report().c_str());
  }
  reader->reset();
  std::printf("%s\n", window.Report().c_str());
  return ReportExpectations(settings, window.Metrics());
}

int TopicMeasure(const std::vector<std::string>& argv, Measure measure) {
  auto invocation = ParseToolArguments(MeasureVerb(measure), argv);
  if (!invocation.ok()) return Fail(invocation.status());
  if (invocation->arguments.help) return kExitOk;
  auto options = ParseMeasureOptions(invocation->arguments, measure);
  if (!options.ok()) return Fail(options.status());
  return RunMeasure(*invocation, *options);
}

struct PubOptions {
  std::string topic;
  std::string type_name;
  std::string values;  // YAML
  Clock::duration period = std::chrono::seconds(1);
  std::optional<long long> times;  // --once, --times; nullopt: until stopped
  long long wait_readers = 0;
  monitor::EndpointQos qos;  // the writer's
};

ToolVerb PubVerb() {
  return {.name = "topic pub",
          .usage = "plexus topic pub TOPIC TYPE [VALUES] [options]",
          .description =
              "Publishes samples of TYPE on TOPIC. VALUES is YAML ('{value: 1.5}'); fields it "
              "does not name keep\ntheir defaults, and a header.stamp_ns or header.seq left 0 is "
              "filled in (realtime clock, count).\nRuns until --once/--times, --timeout or "
              "SIGINT.",
          .options = {{"rate", "HZ", "publish at this rate (default 1)", false, 'r'},
                      {"once", "", "publish one sample, then exit (waits for readers, as ros2 -w)",
                       false, '1'},
                      {"times", "N", "publish N samples, then exit", false, 't'},
                      {"wait-readers", "N",
                       "wait for N matched readers before publishing (default: 1 with --once or "
                       "--times, else 0)"},
                      {"reliability", "KIND", "reliable (default) or best_effort"},
                      {"durability", "KIND", "volatile (default) or transient_local"},
                      {"depth", "N", "history depth (default 10)"},
                      kDomainOption,
                      kTimeoutOption,
                      kExpectOption,
                      kIdlOption,
                      kPluginOption},
          .metrics = {{"samples", "", "samples published"},
                      {"readers", "", "the most readers matched at one time during the run"}},
          .min_positionals = 2,
          .max_positionals = 3,
          .positionals_wanted = "TOPIC TYPE [VALUES]"};
}

// The options topic pub adds to the common ones; kInvalidArgument naming a bad one.
Result<PubOptions> ParsePubOptions(const ParsedArguments& arguments) {
  PubOptions options;
  options.topic = arguments.positionals[0];
  options.type_name = arguments.positionals[1];
  options.values = arguments.positionals.size() == 3 ? arguments.positionals[2] : "";
  if (auto text = arguments.Value("rate")) {
    const std::optional<double> hz = ParseDouble(*text);
    if (!hz || *hz < 1e-6 || *hz > 1e6) {
      return Status::InvalidArgument("--rate needs a number of Hz in [1e-6, 1e6], not \"" + *text +
                                     "\"");
    }
    options.period =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / *hz));
  }
  if (arguments.Has("once")) options.times = 1;
  if (auto text = arguments.Value("times")) {
    PLEXUS_ASSIGN_OR_RETURN(options.times, ParseCount("times", *text, 1, 1'000'000'000));
  }
  // As ros2 topic pub -w: with a set number of samples, wait for a reader, or the first go to
  // nobody.
  options.wait_readers = options.times ? 1 : 0;
  if (auto text = arguments.Value("wait-readers")) {
    PLEXUS_ASSIGN_OR_RETURN(options.wait_readers, ParseCount("wait-readers", *text, 0, 1000));
  }
  PLEXUS_ASSIGN_OR_RETURN(
      options.qos, monitor::QosFromOptions(arguments.Value("reliability").value_or("reliable"),
                                           arguments.Value("durability").value_or("volatile"),
                                           arguments.Value("depth").value_or("10")));
  options.qos.topic_name = options.topic;
  options.qos.type_name = options.type_name;
  return options;
}

int RunPub(const ToolInvocation& invocation, const PubOptions& options) {
  const ToolSettings& settings = invocation.settings;
  auto catalog = LoadTypeCatalog(invocation.arguments, settings);
  if (!catalog.ok()) return Fail(catalog.status());
  const reflect::Type* type = catalog->Find(options.type_name);
  if (type == nullptr) {
    return Fail(kExitBadArguments, "unknown type " + options.type_name +
                                       ": topic pub knows Plexus types, the plugins' types and "
                                       "those of --idl files (plexus plugins lists the plugins)");
  }
  auto value = reflect::ParseValueText(*type, options.values);
  if (!value.ok()) return Fail(kExitBadArguments, "VALUES: " + value.message());
  const std::optional<reflect::FieldPath> stamp_field = UnsignedField(*type, "header.stamp_ns");
  const std::optional<reflect::FieldPath> seq_field = UnsignedField(*type, "header.seq");
  auto field_is_zero = [&](const std::optional<reflect::FieldPath>& path) {
    if (!path) return false;
    auto selected = reflect::SelectField(*value, *path);
    return selected.ok() && std::get<std::uint64_t>((*selected)->data) == 0;
  };
  const bool fill_stamp = field_is_zero(stamp_field);
  const bool fill_seq = field_is_zero(seq_field);

  InstallStopSignals();
  auto opened = OpenDomain(settings);
  if (!opened.ok()) return Fail(opened.status());
  const std::unique_ptr<monitor::DomainView> view = *std::move(opened);
  auto writer = monitor::RawWriter::Create(*view, options.topic, options.type_name,
                                           reflect::IsKeyed(*type), type, options.qos);
  if (!writer.ok()) return Fail(kExitDdsError, writer.message());
  const Clock::time_point deadline = settings.Deadline();
  if (const std::string lacking =
          WaitForReaders({writer->get()}, {options.topic}, options.wait_readers, deadline);
      !lacking.empty()) {
    return Fail(kExitFailed, lacking);
  }

  long long published = 0;
  int most_readers = 0;
  Clock::time_point next = Clock::now();
  while (!StopRequested() && (!options.times || published < *options.times) &&
         Clock::now() < deadline) {
    reflect::Value sample = *value;
    auto set = [&](const reflect::FieldPath& path, std::uint64_t number) {
      auto* field = const_cast<reflect::Value*>(*reflect::SelectField(sample, path));
      field->data = number;
    };
    if (fill_stamp) set(*stamp_field, static_cast<std::uint64_t>(monitor::RealtimeNs()));
    if (fill_seq) set(*seq_field, static_cast<std::uint64_t>(published + 1));
    auto payload = reflect::EncodeSample(*type, sample);
    if (!payload.ok()) return Fail(kExitBadArguments, "VALUES: " + payload.message());
    Status written = (*writer)->Write(*payload);
    if (!written.ok()) return Fail(kExitDdsError, written.message());
    ++published;
    most_readers = std::max(most_readers, (*writer)->counts().matched);
    std::printf("publishing #%lld on %s\n", published, options.topic.c_str());
    std::fflush(stdout);
    if (options.times && published >= *options.times) break;
    next += options.period;
    WaitUntil(std::min(next, deadline));
  }
  const std::map<std::string, double> measured = {{"samples", static_cast<double>(published)},
                                                  {"readers", static_cast<double>(most_readers)}};
  writer->reset();  // waits for reliable readers' acknowledgements
  return ReportExpectations(settings, measured);
}

int TopicPub(const std::vector<std::string>& argv) {
  auto invocation = ParseToolArguments(PubVerb(), argv);
  if (!invocation.ok()) return Fail(invocation.status());
  if (invocation->arguments.help) return kExitOk;
  auto options = ParsePubOptions(invocation->arguments);
  if (!options.ok()) return Fail(options.status());
  return RunPub(*invocation, *options);
}

}  // namespace

int TopicCommand(const std::vector<std::string>& arguments) {
  constexpr const char* kVerbs = "list, info, echo, hz, bw, delay, pub";
  if (arguments.empty() || arguments[0] == "--help" || arguments[0] == "-h") {
    std::cout << "Usage: plexus topic VERB [arguments]\n\nVerbs: " << kVerbs
              << "\n`plexus topic VERB --help` describes each. Exit codes: 0 ok, 1 an "
                 "expectation failed\n(or the verb could not do its job), 2 DDS error, 3 bad "
                 "arguments.\n";
    return arguments.empty() ? kExitBadArguments : kExitOk;
  }
  const std::string verb = arguments[0];
  const std::vector<std::string> rest(arguments.begin() + 1, arguments.end());
  if (verb == "list") return TopicList(rest);
  if (verb == "info") return TopicInfo(rest);
  if (verb == "echo") return TopicEcho(rest);
  if (verb == "hz") return TopicMeasure(rest, Measure::kRate);
  if (verb == "bw") return TopicMeasure(rest, Measure::kBandwidth);
  if (verb == "delay") return TopicMeasure(rest, Measure::kDelay);
  if (verb == "pub") return TopicPub(rest);
  return Fail(kExitBadArguments, "unknown verb \"topic " + verb + "\"; topic verbs: " + kVerbs);
}

}  // namespace plexus::cli
