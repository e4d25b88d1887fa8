#include "launch/system_check.h"

#include <map>

#include "util/text_distance.h"

namespace plexus::launch {

namespace {

using util::Quoted;

std::string Milliseconds(TimeNs ns) {
  return ns == 0 ? std::string("none")
                 : FormatParameterValue(static_cast<double>(ns) / 1e6) + " ms";
}

// One side of a topic between processes: the process, and its graph's view of the topic.
struct Side {
  const CheckedProcess* process = nullptr;
  const graph::ResolvedTopic* topic = nullptr;
  graph::Endpoint endpoint;  // the writer, or the first reader

  const graph::GraphSpec& spec() const { return process->loaded.graph; }

  // "process "control" (control.xml:20 pid.command; <topic> at control.xml:5)"
  std::string Describe() const {
    std::string text = "process " + Quoted(process->spec->name) + " (";
    for (const graph::ComponentSpec& component : spec().components) {
      if (component.name != endpoint.component) continue;
      for (const graph::PortBinding& binding : component.bindings) {
        if (binding.port == endpoint.port && binding.topic == topic->name) {
          text += binding.where.ToString() + " ";
        }
      }
    }
    text += endpoint.component + "." + endpoint.port;
    if (const graph::TopicSpec* declared = Declaration()) {
      text += "; <topic> at " + declared->where.ToString();
    } else {
      text += "; default QoS";
    }
    return text + ")";
  }

  const graph::TopicSpec* Declaration() const {
    for (const graph::TopicSpec& declared : spec().topics) {
      if (declared.name == topic->name) return &declared;
    }
    return nullptr;
  }
};

class CrossProcessCheck {
 public:
  explicit CrossProcessCheck(std::vector<Diagnostic>& errors) : errors_(errors) {}

  void Run(const std::vector<std::unique_ptr<CheckedProcess>>& processes) {
    std::map<std::string, std::vector<Side>> writers;
    std::map<std::string, std::vector<Side>> readers;
    for (const auto& process : processes) {
      if (!process->dds) continue;
      for (const graph::ResolvedTopic& topic : process->validation.graph->topics) {
        if (topic.writer) {
          writers[topic.name].push_back({process.get(), &topic, *topic.writer});
        } else if (!topic.readers.empty()) {
          readers[topic.name].push_back({process.get(), &topic, topic.readers.front()});
        }
      }
    }
    for (const auto& [name, sides] : writers) {
      for (std::size_t i = 1; i < sides.size(); ++i) {
        if (SamePartitionedGraph(sides[0], sides[i])) continue;
        Error(sides[i], "topic " + Quoted(name) +
                            " is written in two processes: " + sides[i].Describe() + " and " +
                            sides[0].Describe() + "; a topic has one writer");
      }
      const auto read = readers.find(name);
      if (read == readers.end()) continue;
      for (const Side& reader : read->second) {
        if (!SamePartitionedGraph(sides[0], reader)) Match(sides[0], reader);
      }
    }
  }

 private:
  // Two host parts of one partitioned graph: `plexus check GRAPH` checks their topics.
  static bool SamePartitionedGraph(const Side& a, const Side& b) {
    return !a.process->spec->host.empty() && !b.process->spec->host.empty() &&
           a.process->spec->graph_file == b.process->spec->graph_file;
  }

  void Error(const Side& at, std::string message) {
    errors_.push_back({at.process->spec->where, std::move(message)});
  }

  void Match(const Side& writer, const Side& reader) {
    const std::string topic = "topic " + Quoted(writer.topic->name) + ": ";
    const std::string both =
        "; " + reader.Describe() + " reads it, " + writer.Describe() + " writes it";
    for (const Side* side : {&writer, &reader}) {
      if (side->topic->exported) continue;
      Error(reader, topic + "process " + Quoted(side->process->spec->name) +
                        " does not export it (export=\"false\"), so it never leaves that process" +
                        both + "; export it in both graphs");
    }
    const TypeSupport* written = writer.topic->type;
    const TypeSupport* wanted = reader.topic->type;
    if (written != nullptr && wanted != nullptr && written->name != wanted->name) {
      Error(reader, topic + "written as " + std::string(written->name) + " but read as " +
                        std::string(wanted->name) + both + "; DDS matches only the same type");
    }
    const graph::QosSpec& offered = writer.topic->qos;
    const graph::QosSpec& requested = reader.topic->qos;
    if (offered.reliability == graph::Reliability::kBestEffort &&
        requested.reliability == graph::Reliability::kReliable) {
      Error(reader, topic + "the reader requests reliable, the writer offers best_effort" + both +
                        "; DDS never matches a best-effort writer with a reliable reader: declare "
                        "the same reliability in both graphs");
    }
    // Deadline and liveliness: the offered period or lease must be no longer than the requested
    // one, and "none" (0) is infinitely long.
    const auto longer = [](TimeNs offer, TimeNs request) {
      return request > 0 && (offer == 0 || offer > request);
    };
    if (longer(offered.deadline_ns, requested.deadline_ns)) {
      Error(reader, topic + "the reader requests a deadline of " +
                        Milliseconds(requested.deadline_ns) + ", the writer offers " +
                        Milliseconds(offered.deadline_ns) + both +
                        "; DDS matches only a writer whose deadline_ms is at most the reader's");
    }
    if (longer(offered.liveliness_ns, requested.liveliness_ns)) {
      Error(reader, topic + "the reader requests a liveliness lease of " +
                        Milliseconds(requested.liveliness_ns) + ", the writer offers " +
                        Milliseconds(offered.liveliness_ns) + both +
                        "; DDS matches only a writer whose liveliness_ms is at most the reader's");
    }
  }

  std::vector<Diagnostic>& errors_;
};

// The options the system gives itself: a process' own must not give them again.
void CheckArgumentsAgainstSystem(const SystemSpec& system, const ProcessSpec& process,
                                 std::vector<Diagnostic>& errors) {
  for (const ArgumentSpec& arg : process.args) {
    const std::string& word = arg.value;
    if (system.domain_id && (word == "--domain" || word.starts_with("--domain="))) {
      errors.push_back({arg.where, "<arg> " + Quoted(word) + ": the system's domain=\"" +
                                       std::to_string(*system.domain_id) +
                                       "\" gives every process its domain"});
    }
    if (word == "--host" || word.starts_with("--host=")) {
      errors.push_back({arg.where, "<arg> " + Quoted(word) +
                                       ": give the host part with the "
                                       "process' host= attribute"});
    }
  }
}

// The <arg> that gives `override_text` ("--set=X", or "X" after "--set"), where its mistakes are
// reported; else the process.
SourceLocation SetLocation(const ProcessSpec& process, const std::string& override_text) {
  for (std::size_t i = 0; i < process.args.size(); ++i) {
    const std::string& value = process.args[i].value;
    if (value == "--set=" + override_text ||
        (value == override_text && i > 0 && process.args[i - 1].value == "--set")) {
      return process.args[i].where;
    }
  }
  return process.where;
}

}  // namespace

CheckedSystem CheckSystem(const SystemSpec& system, const graph::ComponentCatalog& catalog,
                          const ArgumentReader& read_arguments) {
  CheckedSystem checked;
  bool all_valid = true;
  for (const ProcessSpec& process : system.processes) {
    auto& entry = checked.processes.emplace_back(std::make_unique<CheckedProcess>());
    entry->spec = &process;
    entry->run_arguments = {"run", process.graph_file};
    if (!process.host.empty()) {
      entry->run_arguments.insert(entry->run_arguments.end(), {"--host", process.host});
    }
    if (system.domain_id) {
      entry->run_arguments.insert(entry->run_arguments.end(),
                                  {"--domain", std::to_string(*system.domain_id)});
    }
    std::vector<std::string> words;
    for (const ArgumentSpec& arg : process.args) words.push_back(arg.value);
    entry->run_arguments.insert(entry->run_arguments.end(), words.begin(), words.end());
    CheckArgumentsAgainstSystem(system, process, checked.errors);
    const ProcessArguments arguments = read_arguments(words);
    entry->dds = arguments.dds;
    if (!arguments.problem.empty()) {
      const SourceLocation where = process.args.empty() ? process.where : process.args[0].where;
      checked.errors.push_back({where, "process " + Quoted(process.name) +
                                           ": arguments of plexus run: " + arguments.problem});
    }
    entry->loaded = graph::LoadGraphFile(process.graph_file);
    for (const std::string& override_text : arguments.overrides) {
      graph::ApplyOverrides({override_text}, entry->loaded, SetLocation(process, override_text));
    }
    checked.errors.insert(checked.errors.end(), entry->loaded.errors.begin(),
                          entry->loaded.errors.end());
    if (!entry->loaded.errors.empty()) {
      all_valid = false;
      continue;
    }
    entry->validation = graph::ValidateGraph(entry->loaded.graph, catalog);
    checked.errors.insert(checked.errors.end(), entry->validation.errors.begin(),
                          entry->validation.errors.end());
    all_valid = all_valid && entry->validation.graph.has_value();
  }
  // Topics between graphs mean something only once every graph is whole.
  if (all_valid) CrossProcessCheck(checked.errors).Run(checked.processes);
  graph::SortByLocation(checked.errors, system.file);
  return checked;
}

}  // namespace plexus::launch
