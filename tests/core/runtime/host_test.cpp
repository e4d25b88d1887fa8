// The host built from a real graph and the real standard plugin: no allocation per step after
// activation (with and without the DDS bridge), and diagnostics on the graph clock.
#include "runtime/host.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "graph/graph_xml.h"
#include "plexus/msg/diagnostics.h"
#include "plexus/msg/signals.h"
#include "support/allocation_counter.h"

namespace plexus::internal {
namespace {

// The example loop without the recorder (whose file writing is not the executor's business).
constexpr const char* kLoop = R"(<graph name="loop">
  <component name="reference" type="std/SignalSource" rate="100">
    <param name="waveform" value="sine"/>
    <output port="y" topic="setpoint"/>
  </component>
  <component name="controller" type="std/Pid" rate="100">
    <param name="kp" value="4.0"/>
    <param name="ki" value="8.0"/>
    <param name="output_min" value="-5"/>
    <param name="output_max" value="5"/>
    <input port="reference" topic="setpoint"/>
    <input port="measurement" topic="plant_output"/>
    <output port="command" topic="command"/>
  </component>
  <component name="plant" type="std/FirstOrderPlant" rate="1000">
    <input port="u" topic="command"/>
    <output port="y" topic="plant_output"/>
  </component>
  <component name="limit" type="std/Gain">
    <input port="u" topic="command"/>
    <output port="y" topic="limited"/>
  </component>
  <component name="delay" type="std/Delay" rate="100">
    <input port="u" topic="limited"/>
    <output port="y" topic="delayed"/>
  </component>
</graph>)";

struct BuiltHost {
  PluginCatalog catalog{std::vector<std::string>{PLEXUS_BUILD_PLUGIN_DIR}};
  graph::LoadedGraph loaded;
  graph::ValidationResult validation;
  std::unique_ptr<Host> host;
};

std::unique_ptr<BuiltHost> Build(const RunOptions& options) {
  auto built = std::make_unique<BuiltHost>();
  built->catalog.LoadAll();
  built->loaded = graph::LoadGraphText(kLoop, "loop.xml");
  EXPECT_TRUE(built->loaded.errors.empty());
  built->validation = graph::ValidateGraph(built->loaded.graph, built->catalog);
  EXPECT_TRUE(built->validation.errors.empty())
      << (built->validation.errors.empty() ? "" : built->validation.errors[0].ToString());
  Status status = Status::Ok();
  built->host = Host::Create(built->loaded.graph, *built->validation.graph, built->catalog,
                             options, status);
  EXPECT_TRUE(status.ok()) << status.message();
  EXPECT_TRUE(built->host->Start().ok());
  return built;
}

TEST(Host, StepsAllocateNothingAfterActivationInProcess) {
  auto built = Build({.mode = ClockMode::kSimulated, .duration_ns = 20 * kNsPerSecond,
                      .dds = false});
  plexus::testing::AllocationScope scope;
  const ExecutorReport report = built->host->Run();
  const std::uint64_t allocations = scope.allocations();
  EXPECT_EQ(report.steps, 20u * (100 + 100 + 1000 + 100 + 100) + 20u);
  EXPECT_EQ(allocations, 0u);
}

TEST(Host, StepsAndDdsExportAllocateNothingAfterActivation) {
  auto built = Build({.mode = ClockMode::kSimulated, .duration_ns = 20 * kNsPerSecond,
                      .domain_id = 63, .dds = true});
  // Every topic is exported; Fast DDS' write() allocates, so it must not run on this thread.
  plexus::testing::AllocationScope scope;
  built->host->Run();
  const std::uint64_t allocations = scope.allocations();
  EXPECT_EQ(allocations, 0u) << "allocations on the executor thread with DDS export";
}

TEST(Host, PublishesDiagnosticsOncePerSecondOfGraphTime) {
  auto built = Build({.mode = ClockMode::kSimulated, .duration_ns = 5 * kNsPerSecond,
                      .dds = false});
  built->host->Run();
  TopicBuffer* diagnostics = built->host->FindTopic(kDiagnosticsTopic);
  ASSERT_NE(diagnostics, nullptr);
  // Five components, at t = 0, 1, 2, 3, 4 s.
  ASSERT_EQ(diagnostics->written(), 25u);
  const auto& last =
      *static_cast<const plexus::msg::ComponentDiagnostics*>(diagnostics->Sample(25));
  EXPECT_EQ(last.header().stamp_ns(), 4u * kNsPerSecond);
  EXPECT_EQ(std::string(last.component_name()), "delay");
  EXPECT_EQ(last.state(), plexus::msg::STATE_ACTIVE);
  // The diagnostics publisher runs last in its tick: the steps at t = 0 .. 4 s inclusive.
  EXPECT_EQ(last.step_count(), 401u);
  // In step order: reference, plant, controller, limit, delay.
  const auto& plant =
      *static_cast<const plexus::msg::ComponentDiagnostics*>(diagnostics->Sample(22));
  EXPECT_EQ(std::string(plant.component_name()), "plant");
  EXPECT_EQ(std::string(plant.component_type()), "std/FirstOrderPlant");
  EXPECT_EQ(plant.step_count(), 4001u);
}

}  // namespace
}  // namespace plexus::internal
