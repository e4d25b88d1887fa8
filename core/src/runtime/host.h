// A running graph in one process: topics, component instances, the executor and the DDS bridge,
// made from a validated graph. The `plexus run` command and the tests drive it the same way:
// Create(), Start(), Run(), Shutdown().
//
// Threads. Run() steps the graph on an executor thread of its own while a watchdog thread
// watches each step (step_watchdog.h). A step that never returns is given up on: the component
// is faulted, its safe values go out on DDS from the watchdog's thread, and Run() returns
// although the executor thread is still inside the step. The host is then abandoned: Shutdown()
// deactivates every other component, and what the stuck thread may still use (instances,
// topics, the executor, the DDS bridge, the graph clock) is never freed, though the Host object
// itself may be; if the step returns after all, its thread stops there for good
// (StepRecord::EndStep). The process must end with std::_Exit() rather than a normal exit, whose
// static destructors would wait for Fast DDS threads that may be the stuck ones
// (AnyHostAbandoned()).
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "graph/validator.h"
#include "plexus/result.h"
#include "runtime/dds_bridge.h"
#include "runtime/executor.h"
#include "runtime/parameter_server.h"
#include "runtime/parameter_service.h"
#include "runtime/plugin_loader.h"
#include "runtime/step_watchdog.h"

namespace plexus::internal {

struct RunOptions {
  ClockMode mode = ClockMode::kSimulated;
  TimeNs duration_ns = 0;  // 0: until Stop()
  int domain_id = 0;
  bool dds = true;          // false: in-process only, no participant
  bool statistics = false;  // Fast DDS statistics topics
  std::uint64_t seed = 0;
  std::string output_directory = ".";
  // kSimulated: graph seconds per wall-clock second; 0: as fast as possible.
  double real_time_factor = 0.0;
  // Where the executor says what it steps (a page the supervisor shares); nullptr: the host's.
  StepRecord* step_record = nullptr;
  // The enclave the participant runs in (util/dds_security.h); none: not secured.
  SecuritySpec security;
};

// Name of the topic on which the host publishes per-component diagnostics once per second of
// graph time, one plexus::msg::ComponentDiagnostics per component.
inline constexpr const char* kDiagnosticsTopic = "plexus/diagnostics";
// Name of the topic on which a lockstep host with DDS publishes its graph clock
// (plexus::msg::Clock, 100 times per second of graph time), so that tools see simulated time.
inline constexpr const char* kClockTopic = "plexus/clock";

// What Run() reports beyond the executor's figures.
struct RunReport {
  ExecutorReport executor;
  // The component whose step the watchdog gave up on, or nullptr. Then the host is abandoned.
  const ComponentInstance* hung = nullptr;
};

class Host {
 public:
  // Makes the unconfigured instance of one component of the graph.
  using InstanceFactory = std::function<Result<std::unique_ptr<ComponentInstance>>(
      const std::string& type_name, const std::string& name)>;

  // Makes topics and instances (from the catalog's plugins) and connects them; nothing runs yet.
  static Result<std::unique_ptr<Host>> Create(const graph::GraphSpec& graph,
                                              const graph::ResolvedGraph& resolved,
                                              const PluginCatalog& catalog,
                                              const RunOptions& options);
  // The same with instances from `make_instance`, for components made in process rather than
  // by a plugin (the test runner's drivers and probes).
  static Result<std::unique_ptr<Host>> Create(const graph::GraphSpec& graph,
                                              const graph::ResolvedGraph& resolved,
                                              const InstanceFactory& make_instance,
                                              const RunOptions& options);
  ~Host();

  // Configures, then activates, every component in graph order, then serves the parameters over
  // DDS. On the first failure, undoes what was done (in reverse order) and returns the error.
  Status Start();
  // Runs until the duration elapsed, Stop(), a fault under the stop policy, or a step the
  // watchdog gave up on.
  RunReport Run();
  // Async-signal-safe.
  void Stop();
  // Deactivates, then cleans up, every component in the reverse of the start order, and sends
  // the safe values out over DDS. Idempotent.
  void Shutdown();

  // A step of this host never returned (see the top of this file).
  bool abandoned() const { return abandoned_; }
  // Some host of this process was abandoned: end it with std::_Exit().
  static bool AnyHostAbandoned();

  const std::vector<std::unique_ptr<ComponentInstance>>& instances() const { return instances_; }
  // The in-process topic named `name`, or nullptr.
  TopicBuffer* FindTopic(const std::string& name) const;
  const TimeNs* clock() const { return now_ns_.get(); }
  // The graph's parameters at run time; served over DDS when the host has a participant.
  ParameterService& parameters() const { return *parameters_; }
  // Each scheduled component's step budget and watchdog time (0: none), in instances() order.
  const std::vector<TimeNs>& budgets_ns() const { return budgets_ns_; }
  const std::vector<TimeNs>& watchdogs_ns() const { return watchdogs_ns_; }

 private:
  Host() = default;
  // On the watchdog's thread.
  void OnHungStep(std::size_t component, TimeNs elapsed_ns);
  // Writes `instance`'s declared safe values straight to DDS (any thread).
  void PublishSafeValuesNow(const ComponentInstance& instance);
  void Wake() const;

  RunOptions options_;
  std::string graph_directory_;
  // The graph clock: written by the executor, read by topics. Apart from the host, so that an
  // abandoned host can leave it to the stuck thread (like the instances and topics) and be freed.
  std::unique_ptr<TimeNs> now_ns_ = std::make_unique<TimeNs>(0);
  // Destruction order matters: the bridge (which reads topics) before the topics, the topics
  // (which refer to types in plugins) before the instances, which keep the plugins loaded.
  std::vector<std::unique_ptr<ComponentInstance>> instances_;
  std::vector<std::unique_ptr<TopicBuffer>> topics_;
  std::unique_ptr<DdsBridge> bridge_;
  std::unique_ptr<ParameterService> parameters_;       // the executor's prologue
  std::unique_ptr<ParameterServer> parameter_server_;  // on the bridge's participant, from Start()
  std::unique_ptr<Executor> executor_;
  std::vector<TimeNs> budgets_ns_;
  std::vector<TimeNs> watchdogs_ns_;
  TopicBuffer* diagnostics_topic_ = nullptr;
  std::string host_name_;
  std::size_t started_ = 0;  // instances configured (and maybe activated), in order
  bool shut_down_ = false;
  bool abandoned_ = false;
  // Signalled when the executor thread ends, the watchdog gives up on a step, or Stop().
  int wake_fd_ = -1;
  std::atomic<bool> stop_requested_{false};
  std::atomic<const ComponentInstance*> hung_{nullptr};
};

}  // namespace plexus::internal
