#include "graph/validator.h"

#include <algorithm>
#include <cctype>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

#include "util/text_distance.h"

namespace plexus::graph {

using util::DidYouMean;
using util::Join;
using util::NearestNames;
using util::Quoted;
using util::SortByDistance;

namespace {

std::string QuotedList(const std::vector<std::string>& items) {
  std::vector<std::string> quoted;
  for (const auto& item : items) quoted.push_back(Quoted(item));
  return Join(quoted);
}

std::string TypeName(const PortSchema& port) {
  if (port.any_type) return "any type";
  // A schema from a plugin could lack a type; the message must still be printable.
  return port.type == nullptr ? "<no type>" : std::string(port.type->name);
}

const char* DirectionName(PortDirection direction) {
  return direction == PortDirection::kInput ? "input" : "output";
}

// "component "pid" (std/Pid)", the way the host names a component in its messages.
std::string Describe(const ComponentSpec& spec) {
  return "component " + Quoted(spec.name) + " (" + spec.type + ")";
}

// "component type std/Pid (plugin /usr/lib/plexus/plugins/libplexus_std.so)", for the mistakes
// of a plugin rather than of the graph.
std::string DescribeType(const ComponentSchema& schema) {
  std::string description = "component type " + schema.type_name;
  if (!schema.plugin_file.empty()) description += " (plugin " + schema.plugin_file + ")";
  return description;
}

std::string DescribeParameter(const ParameterSchema& parameter) {
  std::string description = parameter.name + " (" + ParameterTypeName(parameter.type);
  if (!parameter.unit.empty() && parameter.unit != "1") description += ", " + parameter.unit;
  return description + ")";
}

std::string DescribePort(const PortSchema& port) {
  return port.name + " (" + DirectionName(port.direction) + ", " + TypeName(port) + ")";
}

// Component names are identifiers, so that "component.parameter" splits at the first dot and
// the name can appear in topic and log names unchanged.
bool IsValidComponentName(std::string_view name) {
  if (name.empty() || std::isdigit(static_cast<unsigned char>(name.front()))) return false;
  return std::all_of(name.begin(), name.end(),
                     [](unsigned char c) { return std::isalnum(c) || c == '_'; });
}

// Topic names are segments of letters, digits and '_' joined by '/', which every DDS vendor and
// the ROS 2 naming rules accept.
bool IsValidTopicName(std::string_view name) {
  if (name.empty() || name.front() == '/' || name.back() == '/') return false;
  if (name.find("//") != std::string_view::npos) return false;
  return std::all_of(name.begin(), name.end(),
                     [](unsigned char c) { return std::isalnum(c) || c == '_' || c == '/'; });
}

class Validator {
 public:
  Validator(const GraphSpec& graph, const ComponentCatalog& catalog,
            const std::vector<int>& available_cpus)
      : graph_(graph), catalog_(catalog), available_cpus_(available_cpus) {}

  ValidationResult Run() {
    CheckGraphSettings();
    if (graph_.components.empty()) {
      Error(GraphLocation(),
            "the graph has no components, so a run would do nothing; add a "
            "<component>, or an <include> of a file that has some");
    }
    CheckTopicDeclarations();
    for (const ComponentSpec& spec : graph_.components) CheckComponent(spec);
    CheckTopics();
    CheckHosts();
    CheckInputs();
    std::vector<std::size_t> order = StepOrder();
    ValidationResult result;
    if (errors_.empty()) result.graph = Resolve(order);
    result.errors = std::move(errors_);
    return result;
  }

 private:
  // A component whose type is known: only these are checked past their type.
  struct Node {
    const ComponentSpec* spec = nullptr;
    const ComponentSchema* schema = nullptr;
    std::vector<ParameterValue> parameter_values;
    double rate_hz = 0.0;
  };
  // One port bound to a topic.
  struct Use {
    std::size_t node = 0;
    const PortSchema* port = nullptr;
    const PortBinding* binding = nullptr;
  };
  struct TopicUses {
    std::vector<Use> writers;
    std::vector<Use> readers;
  };

  // The first component that claimed each resource (Component::Claims()).
  struct ClaimedBy {
    const ComponentSpec* spec = nullptr;
    std::string parameter;
    SourceLocation where;
  };
  std::map<std::string, ClaimedBy, std::less<>> claimed_;

  void Error(SourceLocation where, std::string message) {
    errors_.push_back({std::move(where), std::move(message)});
  }

  // "pid.command"
  std::string EndpointName(const Use& use) const {
    return nodes_[use.node].spec->name + "." + use.port->name;
  }

  // The <graph> element; its file alone for graphs built in code.
  SourceLocation GraphLocation() const {
    return graph_.where.file.empty() ? SourceLocation{graph_.file, 0} : graph_.where;
  }

  void CheckGraphSettings() {
    if (graph_.domain_id) {
      if (std::string problem = CheckDomainId(*graph_.domain_id); !problem.empty()) {
        Error(GraphLocation(), std::move(problem));
      }
    }
    const ExecutorSpec& executor = graph_.executor;
    if (std::string problem = CheckPriority(executor.priority); !problem.empty()) {
      Error(executor.where, "<executor>: " + problem);
    }
    bool numbers = true;
    for (const int cpu : executor.cpus) {
      if (std::string problem = CheckCpu(cpu); !problem.empty()) {
        Error(executor.where, "<executor>: " + problem);
        numbers = false;
      }
    }
    // The executor would run unpinned, with only a warning once it had started.
    if (std::string problem = CheckCpusAvailable(executor.cpus, available_cpus_);
        numbers && !problem.empty()) {
      Error(executor.where, "<executor>: " + problem);
    }
  }

  void CheckTopicDeclarations() {
    for (const TopicSpec& topic : graph_.topics) {
      const std::string what = "topic " + Quoted(topic.name);
      if (const std::string problem = TopicNameProblem(topic.name); !problem.empty()) {
        Error(topic.where, problem);
      }
      for (const std::string& problem :
           {CheckDepth(topic.qos.depth), CheckDeadline(topic.qos.deadline_ns)}) {
        if (!problem.empty()) Error(topic.where, what + ": " + problem);
      }
      const auto [first, inserted] = declared_topics_.emplace(topic.name, &topic);
      if (!inserted) {
        Error(topic.where,
              what + " is declared twice; first at " + first->second->where.ToString());
      }
    }
  }

  // Empty when `name` may name a graph's topic.
  static std::string TopicNameProblem(std::string_view name) {
    if (!IsValidTopicName(name)) {
      return "topic name " + Quoted(name) +
             " is not valid: use letters, digits and _ in segments separated by single /";
    }
    // The host writes plexus/diagnostics and plexus/log itself; a graph writer there would be a
    // second writer that no check could see.
    if (name.rfind("plexus/", 0) == 0) {
      return "topic name " + Quoted(name) +
             " is reserved: topics under plexus/ are the host's own (diagnostics, log)";
    }
    return "";
  }

  void CheckComponent(const ComponentSpec& spec) {
    if (!IsValidComponentName(spec.name)) {
      Error(spec.where, "component name " + Quoted(spec.name) +
                            " is not valid: use letters, digits and _, not starting with a digit");
    }
    const auto [first, inserted] = component_locations_.emplace(spec.name, spec.where);
    if (!inserted) {
      Error(spec.where, "duplicate component " + Quoted(spec.name) + "; first defined at " +
                            first->second.ToString());
      return;
    }
    const ComponentSchema* schema = catalog_.Find(spec.type);
    if (schema == nullptr) {
      UnknownType(spec);
      return;
    }
    nodes_.push_back({.spec = &spec, .schema = schema});
    Node& node = nodes_.back();
    CheckTrigger(node);
    CheckParameters(node);
    CheckBindings(nodes_.size() - 1);
  }

  void UnknownType(const ComponentSpec& spec) {
    const std::vector<std::string> known = catalog_.TypeNames();
    std::string message = Describe(spec) + ": unknown component type " + Quoted(spec.type);
    const auto nearest = NearestNames(spec.type, known);
    if (!nearest.empty()) {
      message += "; did you mean " + QuotedList(nearest) + "?";
    } else if (known.empty()) {
      message += "; no component types are known (no plugin provides any)";
    } else {
      std::vector<std::string> sorted = known;
      std::sort(sorted.begin(), sorted.end());
      message += "; known types: " + Join(sorted);
    }
    Error(spec.where, std::move(message));
  }

  void CheckTrigger(Node& node) {
    const ComponentSpec& spec = *node.spec;
    const Trigger& trigger = node.schema->trigger;
    if (trigger.kind == Trigger::Kind::kInput) {
      if (spec.rate_hz) {
        Error(spec.where, Describe(spec) + " runs when input " + Quoted(trigger.input) +
                              " receives a sample, so it takes no rate; remove rate");
      }
      const PortSchema* input = node.schema->FindPort(trigger.input);
      if (input == nullptr || input->direction != PortDirection::kInput) {
        Error(spec.where, "component type " + spec.type + " triggers on input " +
                              Quoted(trigger.input) + ", which it does not declare");
      } else if (input->any_type) {
        Error(spec.where, "component type " + spec.type + " triggers on input " +
                              Quoted(trigger.input) +
                              ", a port of any type, which may take several topics and so "
                              "cannot trigger");
      }
      return;
    }
    node.rate_hz = spec.rate_hz.value_or(trigger.rate_hz);
    std::string problem = CheckRate(node.rate_hz);
    if (problem.empty()) return;
    if (!spec.rate_hz) {
      // SetPeriodicTrigger(0) is no default; any other unusable default is the plugin's mistake.
      const std::string type = DescribeType(*node.schema);
      problem = trigger.rate_hz == 0.0
                    ? type + " declares no default rate; set rate"
                    : type + " declares an unusable default rate: " + problem + "; set rate";
    }
    Error(spec.where, Describe(spec) + ": " + problem);
  }

  void CheckParameters(Node& node) {
    const ComponentSpec& spec = *node.spec;
    const ComponentSchema& schema = *node.schema;
    const std::size_t errors_before = errors_.size();
    // The last setting of each name wins (files in order, then --set); earlier ones are not
    // checked, since an override is how one replaces a bad value.
    std::vector<const ParameterSetting*> last_settings;
    for (const ParameterSetting& setting : spec.parameters) {
      const auto same_name =
          std::find_if(last_settings.begin(), last_settings.end(),
                       [&](const ParameterSetting* seen) { return seen->name == setting.name; });
      if (same_name == last_settings.end()) {
        last_settings.push_back(&setting);
      } else {
        *same_name = &setting;
      }
    }
    node.parameter_values.resize(schema.parameters.size());
    std::vector<bool> set(schema.parameters.size(), false);
    for (const ParameterSetting* setting : last_settings) {
      const ParameterSchema* parameter = schema.FindParameter(setting->name);
      if (parameter == nullptr) {
        UnknownParameter(spec, schema, *setting);
        continue;
      }
      const std::size_t index = static_cast<std::size_t>(parameter - schema.parameters.data());
      set[index] = true;
      Result<ParameterValue> parsed = ParseParameterValue(*parameter, setting->value);
      if (!parsed.ok()) {
        Error(setting->where,
              Describe(spec) + " parameter " + Quoted(parameter->name) + ": " + parsed.message());
        continue;
      }
      node.parameter_values[index] = *std::move(parsed);
    }
    for (std::size_t i = 0; i < schema.parameters.size(); ++i) {
      const ParameterSchema& parameter = schema.parameters[i];
      if (set[i]) continue;
      if (parameter.default_value) {
        // A default that its own declaration refuses (an infinity where none is allowed, a value
        // out of range, an unknown choice) is the plugin's mistake, and would not read back from
        // what `plexus plugins` prints.
        const Result<ParameterValue> reread =
            ParseParameterValue(parameter, FormatParameterValue(*parameter.default_value));
        if (!reread.ok()) {
          Error(spec.where, Describe(spec) + " parameter " + Quoted(parameter.name) +
                                ": the default that " + DescribeType(*node.schema) +
                                " declares is unusable: " + reread.message() +
                                "; set the parameter");
        }
        node.parameter_values[i] = *parameter.default_value;
        continue;
      }
      std::string message = Describe(spec) + " is missing required parameter " +
                            Quoted(parameter.name) + " (" + ParameterTypeName(parameter.type);
      if (!parameter.doc.empty()) message += ": " + parameter.doc;
      Error(spec.where, message + ")");
    }
    if (errors_.size() == errors_before) CheckComponentsOwnRules(node, last_settings);
  }

  // The component's own checks of the values (Component::CheckParameters), so that a graph
  // that checks clean never fails at configure for its parameters. The error points at the line
  // that set the parameter its message starts with, else at the component.
  void CheckComponentsOwnRules(const Node& node,
                               const std::vector<const ParameterSetting*>& settings) {
    // The line that set `parameter`, else the component's.
    const auto where_set = [&](const std::string& parameter) {
      SourceLocation where = node.spec->where;
      for (const ParameterSetting* setting : settings) {
        if (setting->name == parameter) where = setting->where;
      }
      return where;
    };
    const Result<std::vector<Claim>> claims =
        catalog_.CheckParameters(node.schema->type_name, node.parameter_values);
    if (!claims.ok()) {
      const std::string& message = claims.message();
      const std::size_t name_end = message.find_first_not_of(
          "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_");
      Error(where_set(message.substr(0, name_end)), Describe(*node.spec) + ": " + message);
      return;
    }
    // One error per component this one collides with, at its first shared resource: two drives
    // on one node id share every COB-ID that follows from it, and that is one mistake.
    struct Collision {
      const Claim* claim = nullptr;
      const ClaimedBy* holder = nullptr;
      std::size_t more = 0;
    };
    std::vector<Collision> collisions;
    for (const Claim& claim : *claims) {
      // Not a structured binding: clang 14 (the fuzz build) cannot capture one in the lambda.
      const auto emplaced = claimed_.try_emplace(
          claim.resource, ClaimedBy{node.spec, claim.parameter, where_set(claim.parameter)});
      if (emplaced.second) continue;
      const ClaimedBy& holder = emplaced.first->second;
      const auto same_holder = std::find_if(
          collisions.begin(), collisions.end(),
          [&](const Collision& collision) { return collision.holder->spec == holder.spec; });
      if (same_holder != collisions.end()) {
        ++same_holder->more;
      } else {
        collisions.push_back({&claim, &holder, 0});
      }
    }
    for (const Collision& collision : collisions) {
      const ClaimedBy& holder = *collision.holder;
      std::string message = Describe(*node.spec) + " claims " + collision.claim->resource +
                            " (parameter " + Quoted(collision.claim->parameter) + "), which " +
                            Describe(*holder.spec) + " claims at " + holder.where.ToString() +
                            " (parameter " + Quoted(holder.parameter) + ")";
      if (collision.more > 0) {
        message += ", and " + std::to_string(collision.more) + " more resource" +
                   (collision.more == 1 ? "" : "s") + " both claim";
      }
      Error(where_set(collision.claim->parameter), message + "; only one component may have it");
    }
  }

  void UnknownParameter(const ComponentSpec& spec, const ComponentSchema& schema,
                        const ParameterSetting& setting) {
    std::vector<std::string> names;
    for (const auto& parameter : schema.parameters) names.push_back(parameter.name);
    std::string message = Describe(spec) + " has no parameter " + Quoted(setting.name);
    if (names.empty()) {
      Error(setting.where, message + "; " + spec.type + " has no parameters");
      return;
    }
    std::vector<std::string> described;
    for (const auto& name : SortByDistance(setting.name, names)) {
      described.push_back(DescribeParameter(*schema.FindParameter(name)));
    }
    Error(setting.where, message + DidYouMean(setting.name, names,
                                              "parameters of " + spec.type +
                                                  ", nearest first: " + Join(described)));
  }

  void CheckBindings(std::size_t node_index) {
    const Node& node = nodes_[node_index];
    const ComponentSpec& spec = *node.spec;
    // (port, topic) for a port of any type, which takes each of several topics once;
    // (port, "") for the others, which take one topic.
    std::map<std::pair<std::string, std::string>, const PortBinding*> bound;
    for (const PortBinding& binding : spec.bindings) {
      const PortSchema* port = node.schema->FindPort(binding.port);
      if (port == nullptr) {
        UnknownPort(node, binding);
        continue;
      }
      if (port->direction != binding.direction) {
        Error(binding.where, Describe(spec) + ": port " + Quoted(port->name) + " is an " +
                                 DirectionName(port->direction) + " (" + TypeName(*port) +
                                 ") but is bound with <" + DirectionName(binding.direction) +
                                 ">; bind it with <" + DirectionName(port->direction) + ">");
        continue;
      }
      if (port->type == nullptr && !port->any_type) {
        Error(binding.where, "component type " + spec.type + " declares port " +
                                 Quoted(port->name) + " without a type");
        continue;
      }
      const auto [first, inserted] =
          bound.emplace(std::pair{port->name, port->any_type ? binding.topic : ""}, &binding);
      if (!inserted) {
        Error(binding.where, Describe(spec) + ": port " + Quoted(port->name) +
                                 " is bound twice: to topic " + Quoted(first->second->topic) +
                                 " at " + first->second->where.ToString() + " and to topic " +
                                 Quoted(binding.topic));
        continue;
      }
      if (const std::string problem = TopicNameProblem(binding.topic); !problem.empty()) {
        Error(binding.where, problem);
        continue;
      }
      TopicUses& uses = topic_uses_[binding.topic];
      const Use use{.node = node_index, .port = port, .binding = &binding};
      (port->direction == PortDirection::kOutput ? uses.writers : uses.readers).push_back(use);
    }
  }

  void UnknownPort(const Node& node, const PortBinding& binding) {
    const ComponentSpec& spec = *node.spec;
    std::vector<std::string> names;
    std::vector<std::string> described;
    for (const auto& port : node.schema->ports) {
      names.push_back(port.name);
      described.push_back(DescribePort(port));
    }
    std::string message = Describe(spec) + " has no port " + Quoted(binding.port);
    if (names.empty()) {
      message += "; " + spec.type + " has no ports";
    } else {
      message += DidYouMean(binding.port, names, "ports of " + spec.name + ": " + Join(described));
    }
    Error(binding.where, std::move(message));
  }

  // The writer, else the first reader whose port has a type of its own.
  static const Use* FirstTyped(const TopicUses& uses) {
    for (const auto* group : {&uses.writers, &uses.readers}) {
      for (const Use& use : *group) {
        if (!use.port->any_type) return &use;
      }
    }
    return nullptr;
  }

  void CheckTopics() {
    for (const auto& [name, uses] : topic_uses_) {
      // Every typed endpoint is compared with one reference, the writer when there is one;
      // ports of any type take the topic's type.
      const Use* reference = FirstTyped(uses);
      if (reference == nullptr) {
        std::vector<std::string> endpoints;
        for (const auto* group : {&uses.writers, &uses.readers}) {
          for (const Use& use : *group) endpoints.push_back(EndpointName(use));
        }
        const Use& first = uses.writers.empty() ? uses.readers.front() : uses.writers.front();
        Error(first.binding->where,
              "topic " + Quoted(name) + " is used only by ports of any type (" + Join(endpoints) +
                  "), so its type is unknown; a topic fed over DDS needs a reader of its type "
                  "in the graph");
        continue;
      }
      const auto verb = [](const Use& use) {
        return use.port->direction == PortDirection::kOutput ? " writes " : " reads ";
      };
      for (const auto* group : {&uses.writers, &uses.readers}) {
        for (const Use& use : *group) {
          if (use.port->any_type || TypeName(*use.port) == TypeName(*reference->port)) continue;
          Error(use.binding->where, "topic " + Quoted(name) + ": " + EndpointName(*reference) +
                                        verb(*reference) + TypeName(*reference->port) + " but " +
                                        EndpointName(use) + verb(use) + TypeName(*use.port));
        }
      }
      for (std::size_t i = 1; i < uses.writers.size(); ++i) {
        const Use& first = uses.writers.front();
        const Use& other = uses.writers[i];
        Error(other.binding->where,
              "topic " + Quoted(name) + " has two writers: " + EndpointName(first) + " (" +
                  first.binding->where.ToString() + ") and " + EndpointName(other) + " (" +
                  other.binding->where.ToString() + "); a topic has one writer");
      }
      const auto declared = declared_topics_.find(name);
      if (uses.writers.empty() && declared != declared_topics_.end() &&
          !declared->second->exported) {
        std::vector<std::string> readers;
        for (const Use& use : uses.readers) readers.push_back(EndpointName(use));
        Error(declared->second->where,
              "topic " + Quoted(name) + " has readers (" + Join(readers) +
                  ") but no writer in the graph, and export=\"false\" keeps it off DDS, so "
                  "nothing can feed it");
      }
    }
  }

  // A partitioned graph: every component placed on a declared host, and every topic between
  // hosts one that DDS carries to the other side as it is (graph_spec.h, SelectHost).
  void CheckHosts() {
    std::vector<std::string> names;
    for (const HostSpec& host : graph_.hosts) {
      if (!IsValidHostName(host.name)) {
        Error(host.where,
              "host name " + Quoted(host.name) + " is not valid: use letters, digits, _ and -");
      }
      names.push_back(host.name);
    }
    const std::string choices =
        names.empty() ? "the graph declares no hosts; declare each with <host name=...>"
                      : "declared hosts: " + Join(names);
    std::set<std::string> used;
    bool placed = true;
    // Every component, known type or not: a host's components are those the graph places on it.
    for (const ComponentSpec& spec : graph_.components) {
      if (spec.host.empty()) {
        if (!names.empty()) {
          Error(spec.where, Describe(spec) + " is on no host, but the graph is partitioned; " +
                                "give it host=\"...\" (or its <include>); " + choices);
          placed = false;
        }
      } else if (std::find(names.begin(), names.end(), spec.host) == names.end()) {
        Error(spec.where, Describe(spec) + " is placed on undeclared host " + Quoted(spec.host) +
                              DidYouMean(spec.host, names, choices));
        placed = false;
      }
      used.insert(spec.host);
    }
    for (const HostSpec& host : graph_.hosts) {
      if (!used.contains(host.name)) {
        Error(host.where, "host " + Quoted(host.name) +
                              " has no components; place some on it or remove the <host>");
      }
    }
    if (!placed) return;
    for (const auto& [name, uses] : topic_uses_) CheckCrossHostTopic(name, uses);
  }

  static bool IsValidHostName(std::string_view name) {
    return !name.empty() && std::all_of(name.begin(), name.end(), [](unsigned char c) {
      return std::isalnum(c) || c == '_' || c == '-';
    });
  }

  // "sensor.y (host robot)"
  std::string OnHost(const Use& use) const {
    return EndpointName(use) + " (host " + nodes_[use.node].spec->host + ")";
  }

  void CheckCrossHostTopic(const std::string& name, const TopicUses& uses) {
    if (uses.writers.size() != 1) return;  // none: fed from outside; more: reported already
    const Use& writer = uses.writers.front();
    const std::string& writer_host = nodes_[writer.node].spec->host;
    // Per host reading it elsewhere: its readers, and whether one of them has the topic's type.
    std::map<std::string, std::pair<std::vector<const Use*>, bool>> remote;
    for (const Use& reader : uses.readers) {
      const std::string& host = nodes_[reader.node].spec->host;
      if (host == writer_host) continue;
      auto& [readers, typed] = remote[host];
      readers.push_back(&reader);
      typed = typed || !reader.port->any_type;
    }
    if (remote.empty()) return;
    const auto declared = declared_topics_.find(name);
    const TopicSpec* topic = declared == declared_topics_.end() ? nullptr : declared->second;
    for (const auto& [host, readers_typed] : remote) {
      const auto& [readers, typed] = readers_typed;
      const std::string sides =
          "topic " + Quoted(name) + " goes from " + OnHost(writer) + " to " + OnHost(*readers[0]);
      if (topic != nullptr && !topic->exported) {
        Error(topic->where, sides +
                                ", but export=\"false\" keeps it off DDS; remove export or "
                                "place both on one host");
      }
      // The reader's part would not know the type to ask DDS for (a port of any type takes it
      // from the topic's other users, and there are none in that process).
      if (!typed) {
        Error(readers[0]->binding->where,
              sides + ", whose readers on host " + host +
                  " are all ports of any type, so that part cannot know the type to read it as; "
                  "add a reader of type " +
                  TypeName(*writer.port) + " on host " + host + " or place them with the writer");
      }
      // DDS would report a missed deadline every period, and hold the readers at their safe
      // values for good.
      const double rate_hz = nodes_[writer.node].rate_hz;
      if (topic != nullptr && topic->qos.deadline_ns > 0 && rate_hz > 0 &&
          SecondsToNs(1.0 / rate_hz) > topic->qos.deadline_ns) {
        Error(topic->where,
              sides + ": its deadline " + FormatParameterValue(topic->qos.deadline_ns / 1e6) +
                  " ms is shorter than the writer's period " + FormatParameterValue(1e3 / rate_hz) +
                  " ms, so the readers would never get a sample in time; make the "
                  "deadline at least the period");
      }
    }
  }

  // Required inputs must be bound, and so must the input that triggers a component.
  void CheckInputs() {
    std::vector<std::set<std::string>> bound_inputs(nodes_.size());
    for (const auto& [name, uses] : topic_uses_) {
      for (const Use& use : uses.readers) bound_inputs[use.node].insert(use.port->name);
    }
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      const Node& node = nodes_[i];
      for (const PortSchema& port : node.schema->ports) {
        if (port.direction != PortDirection::kInput || bound_inputs[i].contains(port.name)) {
          continue;
        }
        const bool trigger = node.schema->trigger.kind == Trigger::Kind::kInput &&
                             node.schema->trigger.input == port.name;
        if (!port.required && !trigger) continue;
        Error(node.spec->where,
              Describe(*node.spec) + ": " + (trigger ? "input " : "required input ") +
                  Quoted(port.name) + " (" + TypeName(port) + ") is not bound to a topic" +
                  (trigger ? "; the component runs only when it receives a sample" : ""));
      }
    }
  }

  // Kahn's algorithm over feedthrough edges (writer -> reader whose output depends on that input
  // within the tick); the ready node earliest in the graph goes first, so the order is
  // deterministic and keeps graph order where data does not decide. Nodes left over lie on or
  // behind a loop without a delay, which is reported.
  std::vector<std::size_t> StepOrder() {
    struct Edge {
      std::size_t to;
      std::string topic;
    };
    std::vector<std::vector<Edge>> edges(nodes_.size());
    std::vector<std::size_t> in_degree(nodes_.size(), 0);
    for (const auto& [name, uses] : topic_uses_) {
      for (const Use& writer : uses.writers) {
        for (const Use& reader : uses.readers) {
          if (!reader.port->direct_feedthrough) continue;
          edges[writer.node].push_back({reader.node, name});
          ++in_degree[reader.node];
        }
      }
    }
    std::set<std::size_t> ready;
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      if (in_degree[i] == 0) ready.insert(i);
    }
    std::vector<std::size_t> order;
    while (!ready.empty()) {
      const std::size_t next = *ready.begin();
      ready.erase(ready.begin());
      order.push_back(next);
      for (const Edge& edge : edges[next]) {
        if (--in_degree[edge.to] == 0) ready.insert(edge.to);
      }
    }
    if (order.size() == nodes_.size()) return order;

    // Report each loop once: walk from the earliest unordered node that lies on a cycle, along
    // edges into unordered nodes, until a node repeats; the repeated stretch is a loop.
    std::vector<bool> ordered(nodes_.size(), false);
    for (const std::size_t i : order) ordered[i] = true;
    std::vector<bool> reported(nodes_.size(), false);
    for (std::size_t start = 0; start < nodes_.size(); ++start) {
      if (ordered[start] || reported[start]) continue;
      const auto cycle = FindCycleThrough(start, edges, ordered);
      if (cycle.empty()) continue;
      std::vector<std::string> path;
      std::vector<std::string> topics;
      for (const auto& [node, topic] : cycle) {
        path.push_back(nodes_[node].spec->name);
        topics.push_back(topic);
        reported[node] = true;
      }
      path.push_back(nodes_[cycle.front().first].spec->name);
      Error(nodes_[start].spec->where,
            "feedback loop without a delay: " + Join(path, " -> ") + " (topics " +
                QuotedList(topics) +
                "); every input on the loop is direct feedthrough, so no order within one tick "
                "can run it. Insert a one-step delay (component type std/Delay) on one of these "
                "topics");
    }
    return order;
  }

  // A shortest cycle from `start` back to itself through unordered nodes, as (node, topic of the
  // edge leaving it) pairs; empty when `start` is only downstream of a loop.
  template <typename Edges>
  std::vector<std::pair<std::size_t, std::string>> FindCycleThrough(
      std::size_t start, const Edges& edges, const std::vector<bool>& ordered) const {
    // Breadth-first, so the reported loop is the shortest and the search is iterative.
    std::vector<std::optional<std::pair<std::size_t, std::string>>> came_from(nodes_.size());
    std::deque<std::size_t> frontier{start};
    while (!frontier.empty()) {
      const std::size_t node = frontier.front();
      frontier.pop_front();
      for (const auto& edge : edges[node]) {
        if (ordered[edge.to]) continue;
        if (edge.to == start) {
          std::vector<std::pair<std::size_t, std::string>> cycle{{node, edge.topic}};
          for (std::size_t at = node; at != start;) {
            const auto& [previous, topic] = *came_from[at];
            cycle.emplace_back(previous, topic);
            at = previous;
          }
          std::reverse(cycle.begin(), cycle.end());
          return cycle;
        }
        if (came_from[edge.to]) continue;
        came_from[edge.to] = std::pair{node, edge.topic};
        frontier.push_back(edge.to);
      }
    }
    return {};
  }

  ResolvedGraph Resolve(const std::vector<std::size_t>& order) const {
    ResolvedGraph resolved;
    for (const std::size_t i : order) {
      const Node& node = nodes_[i];
      resolved.components.push_back({.spec = node.spec,
                                     .schema = node.schema,
                                     .parameter_values = node.parameter_values,
                                     .rate_hz = node.rate_hz});
    }
    // topic_uses_ is a std::map, so the topics come out sorted by name.
    for (const auto& [name, uses] : topic_uses_) {
      ResolvedTopic topic{.name = name};
      topic.type = FirstTyped(uses)->port->type;
      if (const auto declared = declared_topics_.find(name); declared != declared_topics_.end()) {
        topic.qos = declared->second->qos;
        topic.exported = declared->second->exported;
      }
      if (!uses.writers.empty()) {
        const Use& writer = uses.writers.front();
        topic.writer = Endpoint{nodes_[writer.node].spec->name, writer.port->name};
      }
      for (const Use& reader : uses.readers) {
        topic.readers.push_back({nodes_[reader.node].spec->name, reader.port->name});
      }
      resolved.topics.push_back(std::move(topic));
    }
    return resolved;
  }

  const GraphSpec& graph_;
  const ComponentCatalog& catalog_;
  const std::vector<int>& available_cpus_;
  std::vector<Diagnostic> errors_;
  std::map<std::string, const TopicSpec*> declared_topics_;
  std::map<std::string, SourceLocation> component_locations_;
  std::vector<Node> nodes_;
  std::map<std::string, TopicUses> topic_uses_;
};

std::string FormatDuration(TimeNs ns) {
  return FormatParameterValue(static_cast<double>(ns) / 1e6) + " ms";
}

std::string DescribeQos(const QosSpec& qos) {
  std::string text = qos.reliability == Reliability::kReliable ? "reliable" : "best_effort";
  text += ", depth " + std::to_string(qos.depth);
  if (qos.deadline_ns > 0) text += ", deadline " + FormatDuration(qos.deadline_ns);
  return text;
}

}  // namespace

ValidationResult ValidateGraph(const GraphSpec& graph, const ComponentCatalog& catalog,
                               const std::vector<int>& available_cpus) {
  return Validator(graph, catalog, available_cpus).Run();
}

std::string DescribeResolvedGraph(const GraphSpec& graph, const ResolvedGraph& resolved) {
  std::ostringstream out;
  out << "graph " << Quoted(graph.name.empty() ? graph.file : graph.name) << " (" << graph.file
      << ")\n";
  out << "  domain: " << (graph.domain_id ? std::to_string(*graph.domain_id) : "default") << "\n";
  out << "  seed: " << (graph.seed ? std::to_string(*graph.seed) : "default") << "\n";
  if (graph.executor.priority > 0 || !graph.executor.cpus.empty()) {
    std::vector<std::string> cpus;
    for (const int cpu : graph.executor.cpus) cpus.push_back(std::to_string(cpu));
    out << "  executor: SCHED_FIFO priority " << graph.executor.priority << ", CPUs "
        << (cpus.empty() ? "any" : Join(cpus)) << "\n";
  }
  if (!graph.hosts.empty()) {
    std::vector<std::string> hosts;
    for (const HostSpec& host : graph.hosts) hosts.push_back(host.name);
    out << "  hosts: " << Join(hosts) << "\n";
  }
  out << "components, in step order:\n";
  for (const ResolvedComponent& component : resolved.components) {
    const ComponentSpec& spec = *component.spec;
    const ComponentSchema& schema = *component.schema;
    out << "  " << spec.name << " (" << spec.type << "), ";
    if (!spec.host.empty()) out << "on host " << spec.host << ", ";
    if (schema.trigger.kind == Trigger::Kind::kInput) {
      out << "on input " << Quoted(schema.trigger.input) << "\n";
    } else {
      out << "every " << FormatDuration(SecondsToNs(1.0 / component.rate_hz)) << " ("
          << FormatParameterValue(component.rate_hz) << " Hz)\n";
    }
    for (std::size_t i = 0; i < schema.parameters.size(); ++i) {
      const std::string& name = schema.parameters[i].name;
      const bool from_graph =
          std::any_of(spec.parameters.begin(), spec.parameters.end(),
                      [&](const ParameterSetting& setting) { return setting.name == name; });
      out << "    " << name << " = " << FormatParameterValue(component.parameter_values[i])
          << (from_graph ? "" : " (default)") << "\n";
    }
    for (const PortBinding& binding : spec.bindings) {
      out << "    " << binding.port
          << (binding.direction == PortDirection::kInput ? " <- " : " -> ") << binding.topic
          << "\n";
    }
  }
  out << "topics:\n";
  for (const ResolvedTopic& topic : resolved.topics) {
    out << "  " << topic.name << ": " << (topic.type ? topic.type->name : "<no type>") << ", "
        << DescribeQos(topic.qos) << (topic.exported ? ", exported" : ", in process only") << "\n";
    out << "    writer: "
        << (topic.writer ? topic.writer->component + "." + topic.writer->port : "external (DDS)")
        << "\n";
    std::vector<std::string> readers;
    for (const Endpoint& reader : topic.readers)
      readers.push_back(reader.component + "." + reader.port);
    out << "    readers: " << (readers.empty() ? "none" : Join(readers)) << "\n";
  }
  return out.str();
}

}  // namespace plexus::graph
