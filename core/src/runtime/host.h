// A running graph in one process: topics, component instances, the executor and the DDS bridge,
// made from a validated graph. The `plexus run` command and the tests drive it the same way:
// Create(), Start(), Run(), Shutdown().
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "graph/validator.h"
#include "runtime/dds_bridge.h"
#include "runtime/executor.h"
#include "runtime/plugin_loader.h"

namespace plexus::internal {

struct RunOptions {
  ClockMode mode = ClockMode::kSimulated;
  TimeNs duration_ns = 0;  // 0: until Stop()
  int domain_id = 0;
  bool dds = true;          // false: in-process only, no participant
  bool statistics = false;  // Fast DDS statistics topics
  std::uint64_t seed = 0;
  std::string output_directory = ".";
};

// Name of the topic on which the host publishes per-component diagnostics once per second of
// graph time, one plexus::msg::ComponentDiagnostics per component.
inline constexpr const char* kDiagnosticsTopic = "plexus/diagnostics";

class Host {
 public:
  // Makes the unconfigured instance of one component of the graph.
  using InstanceFactory = std::function<std::unique_ptr<ComponentInstance>(
      const std::string& type_name, const std::string& name)>;

  // Makes topics and instances (from the catalog's plugins) and connects them; nothing runs yet.
  static std::unique_ptr<Host> Create(const graph::GraphSpec& graph,
                                      const graph::ResolvedGraph& resolved,
                                      const PluginCatalog& catalog, const RunOptions& options,
                                      Status& status);
  // The same with instances from `make_instance`, for components made in process rather than
  // by a plugin (the test runner's drivers and probes).
  static std::unique_ptr<Host> Create(const graph::GraphSpec& graph,
                                      const graph::ResolvedGraph& resolved,
                                      const InstanceFactory& make_instance,
                                      const RunOptions& options, Status& status);
  ~Host();

  // Configures, then activates, every component in graph order. On the first failure, undoes
  // what was done (in reverse order) and returns the component's error.
  Status Start();
  // Runs until the duration elapsed or Stop().
  ExecutorReport Run();
  // Async-signal-safe.
  void Stop();
  // Deactivates, then cleans up, every component in the reverse of the start order. Idempotent.
  void Shutdown();

  const std::vector<std::unique_ptr<ComponentInstance>>& instances() const { return instances_; }
  // The in-process topic named `name`, or nullptr.
  TopicBuffer* FindTopic(const std::string& name) const;
  const TimeNs* clock() const { return &now_ns_; }

 private:
  Host() = default;

  RunOptions options_;
  std::string graph_directory_;
  TimeNs now_ns_ = 0;  // the graph clock: written by the executor, read by topics
  // Destruction order matters: the bridge (which reads topics) before the topics, the topics
  // (which refer to types in plugins) before the instances, which keep the plugins loaded.
  std::vector<std::unique_ptr<ComponentInstance>> instances_;
  std::vector<std::unique_ptr<TopicBuffer>> topics_;
  std::unique_ptr<DdsBridge> bridge_;
  std::unique_ptr<Executor> executor_;
  std::size_t started_ = 0;  // instances configured (and maybe activated), in order
  bool shut_down_ = false;
};

}  // namespace plexus::internal
