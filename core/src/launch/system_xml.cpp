#include "launch/system_xml.h"

#include <tinyxml2.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <map>

#include "graph/xml_reader.h"
#include "util/dds_security.h"
#include "util/text_distance.h"
#include "util/text_file.h"

namespace plexus::launch {

namespace {

using graph::kNoCheck;
using tinyxml2::XMLElement;
using util::DidYouMean;
using util::Join;
using util::Quoted;

const ParameterSchema kNonNegativeInteger{.type = ParameterType::kInteger, .min = 0.0};
const ParameterSchema kMilliseconds{.type = ParameterType::kReal, .min = 0.0, .unit = "ms"};

// Process names prefix output lines and name log files: letters, digits, '_' and '-'.
bool IsValidProcessName(std::string_view name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '_' || c == '-';
  });
}

class SystemLoader : private graph::XmlReader {
 public:
  explicit SystemLoader(LoadedSystem& loaded) : XmlReader(loaded.errors), loaded_(loaded) {}

  void Load(const std::string& text, const std::string& file) {
    loaded_.system.file = file;
    tinyxml2::XMLDocument document;
    const XMLElement* root = ParseRoot(document, text, file, "system", "a system file");
    if (root != nullptr) ReadSystem(*root, file);
    graph::SortByLocation(loaded_.errors, file);
  }

 private:
  void ReadSystem(const XMLElement& root, const std::string& file) {
    SystemSpec& system = loaded_.system;
    CheckAttributes(root, file, {"name", "domain"});
    system.where = {file, root.GetLineNum()};
    system.name = std::filesystem::path(file).stem().string();
    if (const char* name = root.Attribute("name")) system.name = name;
    if (const auto domain = Read<std::int64_t>(
            root, file, "domain", {.type = ParameterType::kInteger}, graph::CheckDomainId)) {
      system.domain_id = static_cast<int>(*domain);
    }
    std::vector<ArgumentSpec> system_args;
    std::vector<const XMLElement*> processes;
    for (const XMLElement* child : Children(root, file)) {
      const std::string_view name = child->Name();
      if (name == "machine") {
        ReadMachine(*child, file);
      } else if (name == "process") {
        processes.push_back(child);  // read once every machine is known
      } else if (name == "arg") {
        if (auto arg = ReadArg(*child, file)) system_args.push_back(std::move(*arg));
      } else {
        UnknownElement(*child, root, file, {"machine", "process", "arg"});
      }
    }
    for (const XMLElement* process : processes) ReadProcess(*process, file, system_args);
    if (processes.empty()) {
      Error(system.where, "a system names at least one <process>");
    }
  }

  void ReadMachine(const XMLElement& element, const std::string& file) {
    CheckAttributes(element, file, {"name", "address"});
    ExpectNoChildren(element, file);
    MachineSpec machine{.where = {file, element.GetLineNum()}};
    const auto name = Required(element, file, "name");
    if (const auto address = Required(element, file, "address")) machine.address = *address;
    if (!name) return;
    machine.name = *name;
    if (const auto first = machine_lines_.find(machine.name); first != machine_lines_.end()) {
      Error(machine.where, "duplicate machine " + Quoted(machine.name) + "; first at " + file +
                               ":" + std::to_string(first->second));
      return;
    }
    machine_lines_.emplace(machine.name, machine.where.line);
    loaded_.system.machines.push_back(std::move(machine));
  }

  std::optional<ArgumentSpec> ReadArg(const XMLElement& element, const std::string& file) {
    CheckAttributes(element, file, {"value"});
    ExpectNoChildren(element, file);
    const auto value = Required(element, file, "value");
    if (!value) return std::nullopt;
    return ArgumentSpec{*value, {file, element.GetLineNum()}};
  }

  std::optional<TimeNs> Milliseconds(const XMLElement& element, const std::string& file,
                                     const char* name, bool positive) {
    const auto check = [positive](double ms) {
      return positive && ms == 0.0 ? std::string("0 ms is not positive") : std::string();
    };
    const auto ms = Read<double>(element, file, name, kMilliseconds, check);
    if (!ms) return std::nullopt;
    return static_cast<TimeNs>(*ms * 1e6);
  }

  void ReadProcess(const XMLElement& element, const std::string& file,
                   const std::vector<ArgumentSpec>& system_args) {
    CheckAttributes(element, file,
                    {"name", "machine", "graph", "host", "enclave", "restart", "max_restarts",
                     "restart_delay_ms", "stop_timeout_ms"});
    ProcessSpec process{.where = {file, element.GetLineNum()}};
    const auto name = Required(element, file, "name");
    if (name && !IsValidProcessName(*name)) {
      Error(process.where,
            "process name " + Quoted(*name) + " is not valid: use letters, digits, _ and -");
    }
    ReadMachineOf(element, file, process);
    if (const auto graph_file = Required(element, file, "graph")) {
      process.graph_where = {file, element.FindAttribute("graph")->GetLineNum()};
      process.graph_file =
          (std::filesystem::path(file).parent_path() / *graph_file).lexically_normal().string();
      std::error_code ignored;
      if (!std::filesystem::is_regular_file(process.graph_file, ignored)) {
        Error(process.graph_where, "graph file " + process.graph_file + " does not exist" +
                                       " (a relative graph= is relative to the system file)");
      }
    }
    if (element.FindAttribute("host") != nullptr) {
      if (const auto host = Required(element, file, "host")) process.host = *host;
    }
    if (const tinyxml2::XMLAttribute* enclave = element.FindAttribute("enclave")) {
      process.enclave = enclave->Value();
      process.enclave_where = {file, enclave->GetLineNum()};
      if (std::string problem = internal::CheckEnclaveName(process.enclave); !problem.empty()) {
        Error(process.enclave_where, "process " + Quoted(name.value_or("")) + ": " + problem);
      }
    }
    if (const auto restart = Read<std::string>(
            element, file, "restart",
            {.type = ParameterType::kEnum, .choices = {"never", "on-failure", "always"}},
            kNoCheck)) {
      process.restart = *restart == "always"       ? RestartPolicy::kAlways
                        : *restart == "on-failure" ? RestartPolicy::kOnFailure
                                                   : RestartPolicy::kNever;
    }
    if (const auto max =
            Read<std::int64_t>(element, file, "max_restarts", kNonNegativeInteger, kNoCheck)) {
      process.max_restarts = static_cast<int>(std::min<std::int64_t>(*max, 1'000'000));
    }
    if (const auto delay = Milliseconds(element, file, "restart_delay_ms", false)) {
      process.restart_delay_ns = *delay;
    }
    if (const auto timeout = Milliseconds(element, file, "stop_timeout_ms", true)) {
      process.stop_timeout_ns = *timeout;
    }
    if (process.restart == RestartPolicy::kNever) {
      for (const char* restart_only : {"max_restarts", "restart_delay_ms"}) {
        if (const auto* attribute = element.FindAttribute(restart_only)) {
          Error({file, attribute->GetLineNum()},
                std::string(restart_only) +
                    " means nothing with restart=\"never\" (the default); "
                    "give restart=\"on-failure\" or restart=\"always\"");
        }
      }
    }
    process.args = system_args;
    for (const XMLElement* child : Children(element, file)) {
      if (std::strcmp(child->Name(), "arg") == 0) {
        if (auto arg = ReadArg(*child, file)) process.args.push_back(std::move(*arg));
      } else {
        UnknownElement(*child, element, file, {"arg"});
      }
    }
    if (!name) return;
    process.name = *name;
    if (const auto first = process_lines_.find(process.name); first != process_lines_.end()) {
      Error(process.where, "duplicate process " + Quoted(process.name) + "; first at " + file +
                               ":" + std::to_string(first->second));
      return;
    }
    process_lines_.emplace(process.name, process.where.line);
    loaded_.system.processes.push_back(std::move(process));
  }

  // With machines declared, every process names one of them; without, none does.
  void ReadMachineOf(const XMLElement& element, const std::string& file, ProcessSpec& process) {
    std::vector<std::string> machines;
    for (const MachineSpec& machine : loaded_.system.machines) machines.push_back(machine.name);
    const tinyxml2::XMLAttribute* attribute = element.FindAttribute("machine");
    if (attribute == nullptr) {
      if (!machines.empty()) {
        Error(process.where, graph::Tag("process") +
                                 " is missing required attribute \"machine\" (the "
                                 "system declares machines: " +
                                 Join(machines) + ")");
      }
      return;
    }
    const auto machine = Required(element, file, "machine");
    if (!machine) return;
    const SourceLocation where{file, attribute->GetLineNum()};
    if (machines.empty()) {
      Error(where, "machine " + Quoted(*machine) +
                       " is not declared: the system has no <machine> elements");
    } else if (std::find(machines.begin(), machines.end(), *machine) == machines.end()) {
      Error(where, "unknown machine " + Quoted(*machine) +
                       DidYouMean(*machine, machines, "declared machines: " + Join(machines)));
    }
    process.machine = *machine;
  }

  LoadedSystem& loaded_;
  std::map<std::string, int> machine_lines_;
  std::map<std::string, int> process_lines_;
};

}  // namespace

const char* RestartPolicyName(RestartPolicy policy) {
  switch (policy) {
    case RestartPolicy::kNever:
      return "never";
    case RestartPolicy::kOnFailure:
      return "on-failure";
    case RestartPolicy::kAlways:
      return "always";
  }
  return "never";
}

LoadedSystem LoadSystemFile(const std::string& path) {
  LoadedSystem loaded;
  const Result<std::string> text =
      internal::ReadTextFile(path, internal::kMaxTextFileBytes, "system files");
  if (!text.ok()) {
    loaded.system.file = path;
    loaded.errors.push_back({{path, 0}, "cannot read system file: " + text.message()});
    return loaded;
  }
  SystemLoader(loaded).Load(*text, path);
  return loaded;
}

LoadedSystem LoadSystemText(const std::string& text, const std::string& file_name) {
  LoadedSystem loaded;
  SystemLoader(loaded).Load(text, file_name);
  return loaded;
}

bool IsSystemText(const std::string& text) {
  tinyxml2::XMLDocument document;
  if (document.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) return false;
  const XMLElement* root = document.RootElement();
  return root != nullptr && std::strcmp(root->Name(), "system") == 0;
}

}  // namespace plexus::launch
