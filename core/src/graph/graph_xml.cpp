#include "graph/graph_xml.h"

#include <tinyxml2.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <utility>

#include "graph/xml_reader.h"
#include "plexus/parameters.h"
#include "util/text_distance.h"
#include "util/text_file.h"

namespace plexus::graph {

using util::DidYouMean;
using util::Join;
using util::Quoted;

namespace {

using tinyxml2::XMLAttribute;
using tinyxml2::XMLElement;

class GraphLoader : private XmlReader {
 public:
  explicit GraphLoader(LoadedGraph& loaded) : XmlReader(loaded.errors), loaded_(loaded) {}

  void LoadTopLevel(const std::string& text, const std::string& file_name) {
    loaded_.graph.file = file_name;
    include_chain_.push_back({file_name, CanonicalKey(file_name), {}});
    LoadDocument(text, file_name, /*top_level=*/true);
    include_chain_.pop_back();
  }

 private:
  struct ChainEntry {
    std::string file;            // as reported
    std::string key;             // canonical, to recognize the same file under another spelling
    SourceLocation included_at;  // the <include> that names it; none for the top-level file
  };
  // Where a component or topic is defined, with the <include>s that brought it in: a fragment
  // included twice defines the same names at the same lines, and only the includes tell which.
  struct Definition {
    SourceLocation where;
    std::string includes;  // " (included at top.xml:3 -> mid.xml:2)", outermost first; or empty
    std::string ToString() const { return where.ToString() + includes; }
  };

  Definition DefinitionAt(SourceLocation where) const {
    std::vector<std::string> sites;
    for (std::size_t i = 1; i < include_chain_.size(); ++i) {
      sites.push_back(include_chain_[i].included_at.ToString());
    }
    return {std::move(where), sites.empty() ? "" : " (included at " + Join(sites, " -> ") + ")"};
  }

  static std::string CanonicalKey(const std::string& path) {
    std::error_code error;
    const auto canonical = std::filesystem::weakly_canonical(path, error);
    if (error) return std::filesystem::absolute(path, error).lexically_normal().string();
    return canonical.string();
  }

  // Parses one file's text; returns whether its <graph> could be read at all (well-formed XML
  // with a <graph> root), so that an including file knows whether checking its <set>s means
  // anything.
  bool LoadDocument(const std::string& text, const std::string& file, bool top_level) {
    tinyxml2::XMLDocument document;
    const XMLElement* root = ParseRoot(document, text, file, "graph", "a graph file");
    if (root == nullptr) return false;
    ReadGraph(*root, file, top_level);
    return true;
  }

  // ---- The graph format ----

  // enclave="/robot/drivers": the DDS Security enclave the graph's participants run in.
  void ReadEnclave(const XMLElement& root, const std::string& file) {
    const XMLAttribute* attribute = root.FindAttribute("enclave");
    if (attribute == nullptr) return;
    loaded_.graph.enclave = attribute->Value();
    loaded_.graph.enclave_where = {file, attribute->GetLineNum()};
    if (std::string problem = internal::CheckEnclaveName(loaded_.graph.enclave); !problem.empty()) {
      Error(loaded_.graph.enclave_where, "attribute enclave of <graph>: " + problem);
    }
  }

  void ReadGraph(const XMLElement& root, const std::string& file, bool top_level) {
    CheckAttributes(root, file, {"name", "domain", "seed", "enclave"});
    // An included file may name itself, for its readers; the graph's name is the top file's.
    if (top_level) {
      loaded_.graph.where = {file, root.GetLineNum()};
      if (const char* name = root.Attribute("name")) loaded_.graph.name = name;
      if (const auto domain = Read<std::int64_t>(
              root, file, "domain", {.type = ParameterType::kInteger}, CheckDomainId)) {
        loaded_.graph.domain_id = static_cast<int>(*domain);
      }
      ReadSeed(root, file);
      ReadEnclave(root, file);
    } else {
      for (const char* name : {"domain", "seed", "enclave"}) {
        if (const XMLAttribute* attribute = root.FindAttribute(name)) {
          Error({file, attribute->GetLineNum()}, "only the top-level graph file may set " +
                                                     std::string(name) + "; " + file +
                                                     " is included");
        }
      }
    }
    const XMLElement* executor = nullptr;
    const XMLElement* discovery = nullptr;
    for (const XMLElement* child : Children(root, file)) {
      const std::string_view name = child->Name();
      if (name == "component") {
        ReadComponent(*child, file);
      } else if (name == "topic") {
        ReadTopic(*child, file);
      } else if (name == "include") {
        ReadInclude(*child, file);
      } else if (name == "host") {
        ReadHost(*child, file, top_level);
      } else if (name == "executor") {
        if (!top_level) {
          Error({file, child->GetLineNum()},
                "only the top-level graph file may have an <executor>; " + file + " is included");
        } else if (executor != nullptr) {
          Error({file, child->GetLineNum()}, "second <executor>; the first is at " + file + ":" +
                                                 std::to_string(executor->GetLineNum()));
        } else {
          executor = child;
          ReadExecutor(*child, file);
        }
      } else if (name == "discovery") {
        // How this process finds the others is the process's, as the domain is.
        if (!top_level) {
          Error({file, child->GetLineNum()},
                "only the top-level graph file may have a <discovery>; " + file + " is included");
        } else if (discovery != nullptr) {
          Error({file, child->GetLineNum()}, "second <discovery>; the first is at " + file + ":" +
                                                 std::to_string(discovery->GetLineNum()));
        } else {
          discovery = child;
          ReadDiscovery(*child, file);
        }
      } else {
        UnknownElement(*child, root, file,
                       {"executor", "host", "topic", "include", "component", "discovery"});
      }
    }
  }

  // Seeds are 64-bit unsigned, beyond the int64 range of integer parameters.
  void ReadSeed(const XMLElement& root, const std::string& file) {
    const XMLAttribute* attribute = root.FindAttribute("seed");
    if (attribute == nullptr) return;
    const std::string_view text = attribute->Value();
    std::uint64_t seed = 0;
    const auto result = std::from_chars(text.data(), text.data() + text.size(), seed);
    if (result.ec != std::errc() || result.ptr != text.data() + text.size()) {
      Error({file, attribute->GetLineNum()},
            "attribute seed of <graph>: value " + Quoted(text) +
                " is not an unsigned integer (0 to 18446744073709551615)");
      return;
    }
    loaded_.graph.seed = seed;
  }

  // A time attribute written in milliseconds (may be fractional), as nanoseconds; `check` says
  // what is wrong with a value in range of the conversion, which the errors call `what`.
  std::optional<TimeNs> ReadMilliseconds(const XMLElement& element, const std::string& file,
                                         const char* attribute, const char* what,
                                         std::string (*check)(TimeNs time_ns)) {
    const auto to_ns = [](double ms) { return static_cast<TimeNs>(std::llround(ms * 1e6)); };
    const auto checked = [&](double ms) {
      constexpr double kMaxMs = static_cast<double>(std::numeric_limits<TimeNs>::max()) / 1e6;
      if (!(std::abs(ms) < kMaxMs)) {
        return std::string(what) + " " + FormatParameterValue(ms) + " ms is out of range";
      }
      return check(to_ns(ms));
    };
    const auto ms = Read<double>(element, file, attribute, {.type = ParameterType::kReal}, checked);
    if (!ms) return std::nullopt;
    return to_ns(*ms);
  }

  void ReadExecutor(const XMLElement& element, const std::string& file) {
    CheckAttributes(element, file, {"priority", "cpus", "on_fault"});
    ExpectNoChildren(element, file);
    ExecutorSpec& executor = loaded_.graph.executor;
    executor.where = {file, element.GetLineNum()};
    if (const auto priority = Read<std::int64_t>(
            element, file, "priority", {.type = ParameterType::kInteger}, CheckPriority)) {
      executor.priority = static_cast<int>(*priority);
    }
    const auto check_cpus = [](const std::vector<std::int64_t>& cpus) {
      for (const std::int64_t cpu : cpus) {
        if (std::string problem = CheckCpu(cpu); !problem.empty()) return problem;
      }
      return std::string();
    };
    if (const auto cpus = Read<std::vector<std::int64_t>>(
            element, file, "cpus", {.type = ParameterType::kIntegerArray}, check_cpus)) {
      executor.cpus.assign(cpus->begin(), cpus->end());
    }
    if (const auto on_fault = Read<std::string>(
            element, file, "on_fault",
            {.type = ParameterType::kEnum, .choices = {"continue", "stop"}}, kNoCheck)) {
      executor.on_fault = *on_fault == "stop" ? FaultPolicySpec::kStop : FaultPolicySpec::kContinue;
    }
  }

  // Hosts are the machines of the whole system, which only the top-level file knows; a fragment
  // is placed by the <include host=...> that brings it.
  void ReadHost(const XMLElement& element, const std::string& file, bool top_level) {
    CheckAttributes(element, file, {"name"});
    ExpectNoChildren(element, file);
    const SourceLocation where{file, element.GetLineNum()};
    if (!top_level) {
      Error(where, "only the top-level graph file may declare a <host>; " + file +
                       " is included (place its components with <include host=...>)");
      return;
    }
    const auto name = Required(element, file, "name");
    if (!name) return;
    for (const HostSpec& host : loaded_.graph.hosts) {
      if (host.name == *name) {
        Error(where,
              "host " + Quoted(*name) + " is declared twice; first at " + host.where.ToString());
        return;
      }
    }
    loaded_.graph.hosts.push_back({.name = *name, .where = where});
  }

  void ReadDiscovery(const XMLElement& element, const std::string& file) {
    CheckAttributes(element, file, {"mode", "servers", "peers", "lease_ms"});
    ExpectNoChildren(element, file);
    internal::DiscoverySpec& discovery = loaded_.graph.discovery;
    if (const auto mode = Read<std::string>(
            element, file, "mode",
            {.type = ParameterType::kEnum, .choices = {"simple", "server", "static"}}, kNoCheck)) {
      discovery.mode = *mode == "server"   ? internal::DiscoveryMode::kServer
                       : *mode == "static" ? internal::DiscoveryMode::kStatic
                                           : internal::DiscoveryMode::kSimple;
    }
    // Each list belongs to one mode: given to another, it would be ignored without a word.
    const auto read_list = [&](const char* attribute, internal::DiscoveryMode mode,
                               const char* mode_name, auto parse, std::vector<std::string>& out) {
      const XMLAttribute* list = element.FindAttribute(attribute);
      const SourceLocation where{file, list ? list->GetLineNum() : element.GetLineNum()};
      const std::string prefix = "attribute " + std::string(attribute) + " of <discovery>: ";
      if (list == nullptr) {
        if (discovery.mode == mode) {
          Error(where, "<discovery mode=\"" + std::string(mode_name) + "\"> needs " + attribute);
        }
      } else if (discovery.mode != mode) {
        Error(where, prefix + "only for mode=\"" + mode_name + "\"");
      } else if (std::string problem = parse(list->Value(), out); !problem.empty()) {
        Error(where, prefix + problem);
      }
    };
    read_list("servers", internal::DiscoveryMode::kServer, "server",
              internal::ParseDiscoveryServers, discovery.servers);
    read_list("peers", internal::DiscoveryMode::kStatic, "static", internal::ParseStaticPeers,
              discovery.peers);
    if (const auto lease = ReadMilliseconds(element, file, "lease_ms", "participant lease",
                                            internal::CheckDiscoveryLease)) {
      discovery.lease_ns = *lease;
    }
  }

  void ReadTopic(const XMLElement& element, const std::string& file) {
    CheckAttributes(element, file,
                    {"name", "reliability", "depth", "deadline_ms", "liveliness_ms", "export"});
    ExpectNoChildren(element, file);
    TopicSpec topic{.where = {file, element.GetLineNum()}};
    const auto name = Required(element, file, "name");
    if (const auto reliability = Read<std::string>(
            element, file, "reliability",
            {.type = ParameterType::kEnum, .choices = {"reliable", "best_effort"}}, kNoCheck)) {
      topic.qos.reliability =
          *reliability == "reliable" ? Reliability::kReliable : Reliability::kBestEffort;
    }
    if (const auto depth = Read<std::int64_t>(element, file, "depth",
                                              {.type = ParameterType::kInteger}, CheckDepth)) {
      topic.qos.depth = static_cast<int>(*depth);
    }
    if (const auto deadline =
            ReadMilliseconds(element, file, "deadline_ms", "deadline", CheckDeadline)) {
      topic.qos.deadline_ns = *deadline;
    }
    const auto check_lease = [](TimeNs lease_ns) {
      return lease_ns >= 0
                 ? std::string()
                 : "liveliness lease " + FormatParameterValue(static_cast<double>(lease_ns) / 1e6) +
                       " ms is negative (0 means none)";
    };
    if (const auto lease =
            ReadMilliseconds(element, file, "liveliness_ms", "liveliness lease", check_lease)) {
      topic.qos.liveliness_ns = *lease;
    }
    if (const auto exported =
            Read<bool>(element, file, "export", {.type = ParameterType::kBool}, kNoCheck)) {
      topic.exported = *exported;
    }
    if (!name) return;
    topic.name = *name;
    Definition definition = DefinitionAt(topic.where);
    if (const auto first = topic_locations_.find(topic.name); first != topic_locations_.end()) {
      Error(topic.where, "topic " + Quoted(topic.name) + definition.includes +
                             " is declared twice; first at " + first->second.ToString());
      return;
    }
    topic_locations_.emplace(topic.name, std::move(definition));
    loaded_.graph.topics.push_back(std::move(topic));
  }

  void ReadComponent(const XMLElement& element, const std::string& file) {
    CheckAttributes(element, file, {"name", "type", "rate", "budget_ms", "watchdog_ms", "host"});
    ComponentSpec component{.where = {file, element.GetLineNum()}};
    const char* host = element.Attribute("host");
    component.host = host != nullptr ? host : include_host_;
    const auto name = Required(element, file, "name");
    const auto type = Required(element, file, "type");
    component.rate_hz =
        Read<double>(element, file, "rate", {.type = ParameterType::kReal}, CheckRate);
    component.budget_ns = ReadMilliseconds(element, file, "budget_ms", "budget", CheckStepTime);
    component.watchdog_ns =
        ReadMilliseconds(element, file, "watchdog_ms", "watchdog", CheckStepTime);
    for (const XMLElement* child : Children(element, file)) {
      const std::string_view child_name = child->Name();
      if (child_name == "param") {
        ReadParam(*child, file, component);
      } else if (child_name == "input" || child_name == "output") {
        ReadBinding(*child, file, component);
      } else {
        UnknownElement(*child, element, file, {"param", "input", "output"});
      }
    }
    // Without a name or type nothing can refer to or check the component; its children were
    // still read above so that their own mistakes are reported in the same pass.
    if (!name || !type) return;
    component.name = *name;
    component.type = *type;
    Definition definition = DefinitionAt(component.where);
    if (const auto first = component_locations_.find(component.name);
        first != component_locations_.end()) {
      Error(component.where, "duplicate component " + Quoted(component.name) + definition.includes +
                                 "; first defined at " + first->second.ToString());
      return;
    }
    component_locations_.emplace(component.name, std::move(definition));
    loaded_.graph.components.push_back(std::move(component));
  }

  void ReadParam(const XMLElement& element, const std::string& file, ComponentSpec& component) {
    CheckAttributes(element, file, {"name", "value"});
    std::string text;
    for (const XMLElement* child : Children(element, file, &text)) {
      UnknownElement(*child, element, file, {});
    }
    const auto name = Required(element, file, "name");
    const char* value = element.Attribute("value");
    const bool has_text = !IsBlank(text.c_str());
    const std::string what = "<param name=" + Quoted(name.value_or("")) + ">";
    if (value != nullptr && has_text) {
      Error({file, element.GetLineNum()},
            what + " has both a value attribute and text; give the value once");
      return;
    }
    if (value == nullptr && !has_text) {
      Error({file, element.GetLineNum()},
            what + " has no value; write value=\"...\" or put the value between the tags");
      return;
    }
    if (!name) return;
    component.parameters.push_back({.name = *name,
                                    .value = value != nullptr ? std::string(value) : text,
                                    .where = {file, element.GetLineNum()}});
  }

  void ReadBinding(const XMLElement& element, const std::string& file, ComponentSpec& component) {
    CheckAttributes(element, file, {"port", "topic"});
    ExpectNoChildren(element, file);
    const auto port = Required(element, file, "port");
    const auto topic = Required(element, file, "topic");
    if (!port || !topic) return;
    const bool input = std::strcmp(element.Name(), "input") == 0;
    component.bindings.push_back(
        {.port = *port,
         .topic = *topic,
         .direction = input ? PortDirection::kInput : PortDirection::kOutput,
         .where = {file, element.GetLineNum()}});
  }

  void ReadInclude(const XMLElement& element, const std::string& file) {
    CheckAttributes(element, file, {"file", "host"});
    const SourceLocation where{file, element.GetLineNum()};
    // Components of the fragment (and of the files it includes) without a host of their own.
    const std::string outer_host = include_host_;
    if (const char* host = element.Attribute("host")) include_host_ = host;
    std::vector<const XMLElement*> sets;
    for (const XMLElement* child : Children(element, file)) {
      if (std::strcmp(child->Name(), "set") == 0) {
        sets.push_back(child);
      } else {
        UnknownElement(*child, element, file, {"set"});
      }
    }
    const auto included = Required(element, file, "file");
    const std::size_t first_component = loaded_.graph.components.size();
    const bool loaded = included && LoadIncluded(*included, where);
    include_host_ = outer_host;
    for (const XMLElement* set : sets) {
      ReadSet(*set, file, loaded ? std::optional(first_component) : std::nullopt,
              included.value_or(""));
    }
  }

  // Loads the file an <include> names, relative to the including file; returns whether its
  // <graph> could be read.
  bool LoadIncluded(const std::string& included, const SourceLocation& where) {
    const std::string path =
        (std::filesystem::path(where.file).parent_path() / included).lexically_normal().string();
    const std::string key = CanonicalKey(path);
    const auto cycle_start =
        std::find_if(include_chain_.begin(), include_chain_.end(),
                     [&](const ChainEntry& entry) { return entry.key == key; });
    if (cycle_start != include_chain_.end()) {
      std::string chain;
      for (auto entry = cycle_start; entry != include_chain_.end(); ++entry) {
        chain += entry->file + " -> ";
      }
      Error(where, "recursive include of " + Quoted(included) + ": " + chain + path);
      return false;
    }
    const Result<std::string> text =
        internal::ReadTextFile(path, internal::kMaxTextFileBytes, "graph files");
    if (!text.ok()) {
      Error(where,
            "cannot read included file " + Quoted(included) + " (" + path + "): " + text.message());
      return false;
    }
    include_chain_.push_back({path, key, where});
    const bool read = LoadDocument(*text, path, /*top_level=*/false);
    include_chain_.pop_back();
    return read;
  }

  void ReadSet(const XMLElement& element, const std::string& file,
               std::optional<std::size_t> first_component, const std::string& included) {
    CheckAttributes(element, file, {"param", "value"});
    ExpectNoChildren(element, file);
    const auto param = Required(element, file, "param");
    const char* value = element.Attribute("value");
    const SourceLocation where{file, element.GetLineNum()};
    if (value == nullptr) {
      Error(where, "<set> is missing required attribute \"value\"");
    }
    if (!param) return;
    const auto qualified = SplitQualifiedParameter(*param);
    if (!qualified) {
      Error(where, "<set param=" + Quoted(*param) + ">: expected component.parameter");
      return;
    }
    // An unreadable include was reported already; its components are unknown, not missing.
    if (!first_component || value == nullptr) return;
    auto& components = loaded_.graph.components;
    std::vector<std::string> names;
    for (std::size_t i = *first_component; i < components.size(); ++i) {
      if (components[i].name == qualified->first) {
        components[i].parameters.push_back(
            {.name = qualified->second, .value = value, .where = where});
        return;
      }
      names.push_back(components[i].name);
    }
    std::string message =
        "<set param=" + Quoted(*param) + ">: component " + Quoted(qualified->first) +
        " is not defined in " + included + " or the files it includes" +
        DidYouMean(qualified->first, names,
                   names.empty() ? "it defines no components" : "components there: " + Join(names));
    Error(where, std::move(message));
  }

  LoadedGraph& loaded_;
  // The files being read, outermost first, to recognize and report a recursive include.
  std::vector<ChainEntry> include_chain_;
  std::map<std::string, Definition> component_locations_;
  std::map<std::string, Definition> topic_locations_;
  // The host of the innermost <include host=...> being read; empty at the top.
  std::string include_host_;
};

}  // namespace

std::optional<std::pair<std::string, std::string>> SplitQualifiedParameter(std::string_view text) {
  const std::size_t dot = text.find('.');
  if (dot == std::string_view::npos || dot == 0 || dot + 1 == text.size()) return std::nullopt;
  return std::pair{std::string(text.substr(0, dot)), std::string(text.substr(dot + 1))};
}

LoadedGraph LoadGraphFile(const std::string& path) {
  LoadedGraph loaded;
  const Result<std::string> text =
      internal::ReadTextFile(path, internal::kMaxTextFileBytes, "graph files");
  if (!text.ok()) {
    loaded.graph.file = path;
    loaded.errors.push_back({{path, 0}, "cannot read graph file: " + text.message()});
    return loaded;
  }
  GraphLoader(loaded).LoadTopLevel(*text, path);
  return loaded;
}

LoadedGraph LoadGraphText(const std::string& text, const std::string& file_name) {
  LoadedGraph loaded;
  GraphLoader(loaded).LoadTopLevel(text, file_name);
  return loaded;
}

void ApplyOverride(const std::string& component, const std::string& parameter,
                   const std::string& value, const SourceLocation& where, const std::string& what,
                   LoadedGraph& loaded) {
  auto& components = loaded.graph.components;
  const auto found =
      std::find_if(components.begin(), components.end(),
                   [&](const ComponentSpec& spec) { return spec.name == component; });
  if (found == components.end()) {
    std::vector<std::string> names;
    for (const auto& spec : components) names.push_back(spec.name);
    loaded.errors.push_back({where, what + ": no component " + Quoted(component) + " in the graph" +
                                        DidYouMean(component, names,
                                                   names.empty() ? "it has no components"
                                                                 : "components: " + Join(names))});
    return;
  }
  found->parameters.push_back({.name = parameter, .value = value, .where = where});
}

void ApplyOverrides(const std::vector<std::string>& overrides, LoadedGraph& loaded,
                    const SourceLocation& where) {
  for (const std::string& override_text : overrides) {
    const std::size_t equals = override_text.find('=');
    const auto qualified = SplitQualifiedParameter(
        std::string_view(override_text).substr(0, std::min(equals, override_text.size())));
    if (equals == std::string::npos || !qualified) {
      loaded.errors.push_back(
          {where, "override " + Quoted(override_text) + ": expected component.parameter=value"});
      continue;
    }
    ApplyOverride(qualified->first, qualified->second, override_text.substr(equals + 1), where,
                  "override " + Quoted(override_text), loaded);
  }
}

}  // namespace plexus::graph
