#include "graph/validator.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "component_access.h"
#include "graph/graph_xml.h"
#include "plexus/component.h"
#include "plexus/msg/signals.h"

namespace plexus::graph {
namespace {

using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::Not;
using ::testing::SizeIs;
using ::testing::StartsWith;

const std::string kFixtures = std::string(PLEXUS_TEST_DATA_DIR) + "/fixtures";

// ---- Test-only component types: just their declarations matter to the graph check. ----

class NoStep : public Component {
 public:
  StepResult Step(const StepContext&) override { return StepResult::kOk; }
};

// A periodic signal source.
class Source final : public NoStep {
 public:
  Source() { SetPeriodicTrigger(100.0); }

 private:
  const double& amplitude_ = DeclareReal(
      "amplitude", {.default_value = 1.0, .min = 0.0, .max = 10.0, .unit = "V", .doc = "peak"});
  enum class Waveform { kStep, kSine, kSquare, kChirp };
  const Waveform& waveform_ =
      DeclareEnum<Waveform>("waveform", {.choices = {{"step", Waveform::kStep},
                                                     {"sine", Waveform::kSine},
                                                     {"square", Waveform::kSquare},
                                                     {"chirp", Waveform::kChirp}},
                                         .default_value = Waveform::kStep});
  Output<msg::Scalar>& out_ = DeclareOutput<msg::Scalar>("out", {});
};

class VectorSource final : public NoStep {
 public:
  VectorSource() { SetPeriodicTrigger(10.0); }

 private:
  Output<msg::Vector3>& out_ = DeclareOutput<msg::Vector3>("out", {});
};

// Two direct-feedthrough inputs: the command depends on both within the tick.
class Pid final : public NoStep {
 public:
  Pid() { SetPeriodicTrigger(100.0); }

 private:
  const double& kp_ = DeclareReal(
      "kp", {.default_value = 1.0, .min = 0.0, .max = 100.0, .unit = "1/s", .doc = "gain"});
  const double& ki_ = DeclareReal("ki", {.default_value = 0.0, .min = 0.0});
  const std::vector<double>& limits_ = DeclareRealArray(
      "limits", {.default_value = std::vector<double>{-1.0, 1.0}, .min_size = 2, .max_size = 2});
  Input<msg::Scalar>& reference_ = DeclareInput<msg::Scalar>("reference", {});
  Input<msg::Scalar>& measurement_ = DeclareInput<msg::Scalar>("measurement", {});
  Output<msg::Scalar>& command_ = DeclareOutput<msg::Scalar>("command", {});
};

// Direct feedthrough from u to y, and a parameter without a default.
class Plant final : public NoStep {
 public:
  Plant() { SetPeriodicTrigger(1000.0); }

 private:
  const double& gain_ = DeclareReal("gain", {.doc = "static gain"});
  Input<msg::Scalar>& u_ = DeclareInput<msg::Scalar>("u", {});
  Output<msg::Scalar>& y_ = DeclareOutput<msg::Scalar>("y", {});
};

// A one-step delay: its output does not depend on this tick's input.
class Delay final : public NoStep {
 public:
  Delay() { SetPeriodicTrigger(100.0); }

 private:
  Input<msg::Scalar>& in_ = DeclareInput<msg::Scalar>("in", {.direct_feedthrough = false});
  Output<msg::Scalar>& out_ = DeclareOutput<msg::Scalar>("out", {});
};

// Runs when its input receives a sample.
class Gain final : public NoStep {
 public:
  Gain() { SetInputTrigger(in_); }

 private:
  const double& k_ = DeclareReal("k", {.default_value = 1.0});
  Input<msg::Scalar>& in_ = DeclareInput<msg::Scalar>("in", {});
  Output<msg::Scalar>& out_ = DeclareOutput<msg::Scalar>("out", {});
};

// A required and an optional input.
class Sink final : public NoStep {
 public:
  Sink() { SetPeriodicTrigger(50.0); }

 private:
  Input<msg::Scalar>& in_ = DeclareInput<msg::Scalar>("in", {});
  Input<msg::Vector3>& aux_ = DeclareInput<msg::Vector3>("aux", {.required = false});
};

// Triggered by an input it does not require.
class Listener final : public NoStep {
 public:
  Listener() { SetInputTrigger(event_); }

 private:
  Input<msg::Scalar>& event_ = DeclareInput<msg::Scalar>("event", {.required = false});
};

// Periodic, but without a default rate.
class Unclocked final : public NoStep {
 private:
  Output<msg::Scalar>& out_ = DeclareOutput<msg::Scalar>("out", {});
};

// A plugin's mistakes: default rates no period can hold.
class TooFast final : public NoStep {
 public:
  TooFast() { SetPeriodicTrigger(1e12); }
};

class Backwards final : public NoStep {
 public:
  Backwards() { SetPeriodicTrigger(-1.0); }
};

// Defaults that the declarations themselves refuse, beside ones they take.
class BadDefaults final : public NoStep {
 public:
  BadDefaults() { SetPeriodicTrigger(10.0); }

 private:
  const double& floor_ =
      DeclareReal("floor", {.default_value = -std::numeric_limits<double>::infinity()});
  const double& ceiling_ = DeclareReal(
      "ceiling",
      {.default_value = std::numeric_limits<double>::infinity(), .allow_infinite = true});
  const double& gain_ = DeclareReal("gain", {.default_value = 5.0, .min = 0.0, .max = 1.0});
  const std::vector<double>& weights_ =
      DeclareRealArray("weights", {.default_value = std::vector<double>{1.0, std::nan("")}});
};

class TestCatalog final : public ComponentCatalog {
 public:
  TestCatalog() {
    Add<Source>("test/Source");
    Add<VectorSource>("test/VectorSource");
    Add<Pid>("test/Pid");
    Add<Plant>("test/Plant");
    Add<Delay>("test/Delay");
    Add<Gain>("test/Gain");
    Add<Sink>("test/Sink");
    Add<Listener>("test/Listener");
    Add<Unclocked>("test/Unclocked");
  }

  void Add(ComponentSchema schema) { schemas_[schema.type_name] = std::move(schema); }
  template <typename ComponentType>
  void Add(const std::string& type_name) {
    ComponentType component;
    internal::ComponentAccess::SetIdentity(component, "", type_name);
    Add(ComponentSchema::Of(component, "test component", "libtest.so"));
  }

  const ComponentSchema* Find(std::string_view type_name) const override {
    const auto found = schemas_.find(type_name);
    return found == schemas_.end() ? nullptr : &found->second;
  }
  std::vector<std::string> TypeNames() const override {
    std::vector<std::string> names;
    for (const auto& [name, schema] : schemas_) names.push_back(name);
    return names;
  }

 private:
  std::map<std::string, ComponentSchema, std::less<>> schemas_;
};

class EmptyCatalog final : public ComponentCatalog {
 public:
  const ComponentSchema* Find(std::string_view) const override { return nullptr; }
  std::vector<std::string> TypeNames() const override { return {}; }
};

const TestCatalog& Catalog() {
  static const TestCatalog catalog;
  return catalog;
}

// The test types and the plugin mistakes.
const TestCatalog& MistakesCatalog() {
  static const TestCatalog catalog = [] {
    TestCatalog mistakes;
    mistakes.Add<TooFast>("test/TooFast");
    mistakes.Add<Backwards>("test/Backwards");
    mistakes.Add<BadDefaults>("test/BadDefaults");
    return mistakes;
  }();
  return catalog;
}

// A loaded graph and its check; the result points into the graph, so they live together.
struct Checked {
  LoadedGraph loaded;
  ValidationResult result;
  std::vector<std::string> errors;  // as printed
};

// The machine the graphs of these tests are checked for, whatever runs them (the fixture pins its
// executor to CPUs 0 and 1); ExecutorCpusMustBeAvailableOnThisMachine checks against the real one.
const std::vector<int> kTwoCpus = {0, 1};

std::unique_ptr<Checked> CheckLoaded(LoadedGraph loaded, const ComponentCatalog& catalog) {
  auto checked = std::make_unique<Checked>();
  checked->loaded = std::move(loaded);
  EXPECT_THAT(checked->loaded.errors, IsEmpty()) << checked->loaded.errors.front().ToString();
  checked->result = ValidateGraph(checked->loaded.graph, catalog, kTwoCpus);
  for (const auto& error : checked->result.errors) checked->errors.push_back(error.ToString());
  EXPECT_EQ(checked->result.graph.has_value(), checked->result.errors.empty());
  return checked;
}

std::unique_ptr<Checked> Check(const std::string& xml,
                               const ComponentCatalog& catalog = Catalog()) {
  return CheckLoaded(LoadGraphText(xml, "graph.xml"), catalog);
}

std::vector<std::string> Errors(const std::string& xml) { return Check(xml)->errors; }

std::vector<std::string> Errors(const GraphSpec& graph) {
  std::vector<std::string> errors;
  for (const auto& error : ValidateGraph(graph, Catalog(), kTwoCpus).errors) {
    errors.push_back(error.ToString());
  }
  return errors;
}

std::vector<std::string> Order(const ResolvedGraph& graph) {
  std::vector<std::string> names;
  for (const auto& component : graph.components) names.push_back(component.spec->name);
  return names;
}

std::string Name(const std::optional<Endpoint>& endpoint) {
  return endpoint ? endpoint->component + "." + endpoint->port : "(none)";
}

// ---- ComponentSchema ----

TEST(ComponentSchemaTest, CopiesTheDeclarationsOfAComponent) {
  const ComponentSchema* pid = Catalog().Find("test/Pid");
  ASSERT_NE(pid, nullptr);
  EXPECT_EQ(pid->type_name, "test/Pid");
  EXPECT_EQ(pid->description, "test component");
  EXPECT_EQ(pid->plugin_file, "libtest.so");
  EXPECT_EQ(pid->trigger.kind, Trigger::Kind::kPeriodic);
  EXPECT_EQ(pid->trigger.rate_hz, 100.0);
  ASSERT_THAT(pid->parameters, SizeIs(3));
  EXPECT_EQ(pid->parameters[0].name, "kp");
  EXPECT_EQ(pid->parameters[0].unit, "1/s");
  ASSERT_THAT(pid->ports, SizeIs(3));
  EXPECT_EQ(pid->ports[2].name, "command");
  EXPECT_EQ(pid->ports[2].direction, PortDirection::kOutput);
  EXPECT_EQ(pid->ports[2].type->name, "plexus::msg::Scalar");
  EXPECT_EQ(pid->FindPort("measurement"), &pid->ports[1]);
  EXPECT_EQ(pid->FindPort("nothing"), nullptr);
  EXPECT_EQ(pid->FindParameter("limits"), &pid->parameters[2]);
  EXPECT_EQ(pid->FindParameter("kq"), nullptr);
  const ComponentSchema* delay = Catalog().Find("test/Delay");
  ASSERT_NE(delay, nullptr);
  EXPECT_FALSE(delay->ports[0].direct_feedthrough);
  const ComponentSchema* gain = Catalog().Find("test/Gain");
  ASSERT_NE(gain, nullptr);
  EXPECT_EQ(gain->trigger.kind, Trigger::Kind::kInput);
  EXPECT_EQ(gain->trigger.input, "in");
}

// ---- The valid fixture, resolved ----

TEST(ValidateGraphTest, ResolvesTheClosedLoopFixture) {
  auto checked = CheckLoaded(LoadGraphFile(kFixtures + "/closed_loop.xml"), Catalog());
  ASSERT_THAT(checked->errors, IsEmpty());
  const ResolvedGraph& graph = *checked->result.graph;

  // Writers before their feedthrough readers; the delay needs nothing from this tick, so it
  // goes first, and graph order breaks the remaining ties.
  EXPECT_THAT(Order(graph), ElementsAre("delay", "reference", "pid", "plant"));
  const ResolvedComponent& delay = graph.components[0];
  EXPECT_EQ(delay.schema->type_name, "test/Delay");
  EXPECT_EQ(delay.rate_hz, 100.0);  // the type's default
  const ResolvedComponent& reference = graph.components[1];
  EXPECT_EQ(reference.rate_hz, 50.0);  // the graph's rate
  ASSERT_THAT(reference.parameter_values, SizeIs(2));
  EXPECT_EQ(reference.parameter_values[0], ParameterValue(1.0));
  EXPECT_EQ(reference.parameter_values[1], ParameterValue(std::string("sine")));
  const ResolvedComponent& pid = graph.components[2];
  ASSERT_THAT(pid.parameter_values, SizeIs(3));
  EXPECT_EQ(pid.parameter_values[0], ParameterValue(2.0));
  EXPECT_EQ(pid.parameter_values[1], ParameterValue(0.5));
  EXPECT_EQ(pid.parameter_values[2], ParameterValue(std::vector<double>{-1.0, 1.0}));
  const ResolvedComponent& plant = graph.components[3];
  // The fragment says 1.0, the including file's <set> says 2.0: the last one wins.
  EXPECT_EQ(plant.parameter_values[0], ParameterValue(2.0));
  EXPECT_EQ(plant.rate_hz, 1000.0);

  ASSERT_THAT(graph.topics, SizeIs(4));
  const ResolvedTopic& command = graph.topics[0];
  EXPECT_EQ(command.name, "command");
  EXPECT_EQ(command.type->name, "plexus::msg::Scalar");
  EXPECT_EQ(command.qos.deadline_ns, 20'000'000);
  EXPECT_TRUE(command.exported);
  EXPECT_EQ(Name(command.writer), "pid.command");
  ASSERT_THAT(command.readers, SizeIs(1));
  EXPECT_EQ(command.readers[0].component, "plant");
  EXPECT_EQ(command.readers[0].port, "u");
  const ResolvedTopic& output = graph.topics[1];
  EXPECT_EQ(output.name, "plant_output");
  EXPECT_EQ(output.qos.reliability, Reliability::kBestEffort);
  EXPECT_EQ(output.qos.depth, 4);
  const ResolvedTopic& delayed = graph.topics[2];
  EXPECT_EQ(delayed.name, "plant_output_delayed");
  EXPECT_FALSE(delayed.exported);
  EXPECT_EQ(Name(delayed.writer), "delay.out");
  const ResolvedTopic& setpoint = graph.topics[3];
  EXPECT_EQ(setpoint.name, "reference");
  // Undeclared topics get the default QoS.
  EXPECT_EQ(setpoint.qos.reliability, Reliability::kReliable);
  EXPECT_EQ(setpoint.qos.depth, 1);
  EXPECT_TRUE(setpoint.exported);
}

TEST(DescribeResolvedGraphTest, SummarizesComponentsInOrderAndTopics) {
  const std::string file = kFixtures + "/closed_loop.xml";
  auto checked = CheckLoaded(LoadGraphFile(file), Catalog());
  ASSERT_TRUE(checked->result.graph.has_value());
  const std::string text = DescribeResolvedGraph(checked->loaded.graph, *checked->result.graph);
  EXPECT_EQ(text,
            "graph \"closed_loop\" (" + file +
                ")\n"
                "  domain: 42\n"
                "  seed: 7\n"
                "  executor: SCHED_FIFO priority 80, CPUs 0, 1\n"
                "components, in step order:\n"
                "  delay (test/Delay), every 10 ms (100 Hz)\n"
                "    in <- plant_output\n"
                "    out -> plant_output_delayed\n"
                "  reference (test/Source), every 20 ms (50 Hz)\n"
                "    amplitude = 1 (default)\n"
                "    waveform = sine\n"
                "    out -> reference\n"
                "  pid (test/Pid), every 10 ms (100 Hz)\n"
                "    kp = 2\n"
                "    ki = 0.5\n"
                "    limits = -1, 1 (default)\n"
                "    reference <- reference\n"
                "    measurement <- plant_output_delayed\n"
                "    command -> command\n"
                "  plant (test/Plant), every 1 ms (1000 Hz)\n"
                "    gain = 2\n"
                "    u <- command\n"
                "    y -> plant_output\n"
                "topics:\n"
                "  command: plexus::msg::Scalar, reliable, depth 1, deadline 20 ms, exported\n"
                "    writer: pid.command\n"
                "    readers: plant.u\n"
                "  plant_output: plexus::msg::Scalar, best_effort, depth 4, exported\n"
                "    writer: plant.y\n"
                "    readers: delay.in\n"
                "  plant_output_delayed: plexus::msg::Scalar, reliable, depth 1, in process only\n"
                "    writer: delay.out\n"
                "    readers: pid.measurement\n"
                "  reference: plexus::msg::Scalar, reliable, depth 1, exported\n"
                "    writer: reference.out\n"
                "    readers: pid.reference\n");
}

TEST(DescribeResolvedGraphTest, NamesExternalWritersAndInputTriggers) {
  auto checked = Check(R"(<graph>
  <component name="gain" type="test/Gain">
    <input port="in" topic="remote"/>
  </component>
</graph>)");
  ASSERT_TRUE(checked->result.graph.has_value());
  const std::string text = DescribeResolvedGraph(checked->loaded.graph, *checked->result.graph);
  EXPECT_THAT(text, HasSubstr("graph \"graph.xml\" (graph.xml)\n  domain: default\n"));
  EXPECT_THAT(text, HasSubstr("  gain (test/Gain), on input \"in\"\n    k = 1 (default)\n"));
  EXPECT_THAT(text, HasSubstr("  remote: plexus::msg::Scalar, reliable, depth 1, exported\n"
                              "    writer: external (DDS)\n    readers: gain.in\n"));
  EXPECT_THAT(text, Not(HasSubstr("executor")));
}

// ---- Component types ----

TEST(ValidateGraphTest, ReportsUnknownTypesWithTheNearestOnes) {
  EXPECT_THAT(Errors(R"(<graph>
  <component name="pid" type="test/Pdi"/>
  <component name="plant" type="Plant"/>
  <component name="thermometer" type="acme/Thermometer"/>
</graph>)"),
              ElementsAre("graph.xml:2: error: component \"pid\" (test/Pdi): unknown component "
                          "type \"test/Pdi\"; did you mean \"test/Pid\"?",
                          "graph.xml:3: error: component \"plant\" (Plant): unknown component "
                          "type \"Plant\"; did you mean \"test/Plant\"?",
                          "graph.xml:4: error: component \"thermometer\" (acme/Thermometer): "
                          "unknown component type \"acme/Thermometer\"; known types: test/Delay, "
                          "test/Gain, test/Listener, test/Pid, test/Plant, test/Sink, "
                          "test/Source, test/Unclocked, test/VectorSource"));
  EXPECT_THAT(
      Check(R"(<graph><component name="a" type="std/Pid"/></graph>)", EmptyCatalog())->errors,
      ElementsAre("graph.xml:1: error: component \"a\" (std/Pid): unknown component type "
                  "\"std/Pid\"; no component types are known (no plugin provides any)"));
}

// ---- Parameters ----

TEST(ValidateGraphTest, ReportsUnknownParametersListingTheNearestFirst) {
  EXPECT_THAT(Errors(R"(<graph>
  <component name="pid" type="test/Pid">
    <param name="kq" value="1"/>
    <param name="limit" value="1 2"/>
    <input port="reference" topic="r"/>
    <input port="measurement" topic="m"/>
  </component>
  <component name="sink" type="test/Sink">
    <param name="k" value="1"/>
    <input port="in" topic="x"/>
  </component>
</graph>)"),
              ElementsAre("graph.xml:3: error: component \"pid\" (test/Pid) has no parameter "
                          "\"kq\"; did you mean \"kp\"? parameters of test/Pid, nearest first: "
                          "kp (real, 1/s), ki (real), limits (real[])",
                          "graph.xml:4: error: component \"pid\" (test/Pid) has no parameter "
                          "\"limit\"; did you mean \"limits\"? parameters of test/Pid, nearest "
                          "first: limits (real[]), ki (real), kp (real, 1/s)",
                          "graph.xml:9: error: component \"sink\" (test/Sink) has no parameter "
                          "\"k\"; test/Sink has no parameters"));
}

TEST(ValidateGraphTest, ReportsMissingRequiredParametersWithTheirType) {
  EXPECT_THAT(Errors(R"(<graph>
  <component name="plant" type="test/Plant">
    <input port="u" topic="u"/>
  </component>
</graph>)"),
              ElementsAre("graph.xml:2: error: component \"plant\" (test/Plant) is missing "
                          "required parameter \"gain\" (real: static gain)"));
  EXPECT_THAT(Errors(R"(<graph>
  <component name="plant" type="test/Plant">
    <param name="gain" value="3"/>
    <input port="u" topic="u"/>
  </component>
</graph>)"),
              IsEmpty());
}

TEST(ValidateGraphTest, ReportsBadValuesNamingComponentParameterAndRange) {
  EXPECT_THAT(Errors(R"(<graph>
  <component name="pid" type="test/Pid">
    <param name="kp" value="abc"/>
    <param name="ki" value="-1"/>
    <param name="limits" value="1, 2, 3"/>
    <input port="reference" topic="r"/>
    <input port="measurement" topic="m"/>
  </component>
  <component name="wave" type="test/Source">
    <param name="waveform" value="tri"/>
    <param name="amplitude" value="150"/>
  </component>
</graph>)"),
              ElementsAre("graph.xml:3: error: component \"pid\" (test/Pid) parameter \"kp\": "
                          "value \"abc\" is not a real number",
                          "graph.xml:4: error: component \"pid\" (test/Pid) parameter \"ki\": "
                          "value -1 is out of range: it must be >= 0",
                          "graph.xml:5: error: component \"pid\" (test/Pid) parameter "
                          "\"limits\": value \"1, 2, 3\" has 3 elements; real[] needs exactly 2",
                          "graph.xml:10: error: component \"wave\" (test/Source) parameter "
                          "\"waveform\": value \"tri\" is not one of: step, sine, square, chirp",
                          "graph.xml:11: error: component \"wave\" (test/Source) parameter "
                          "\"amplitude\": value 150 is out of range [0, 10] V"));
}

TEST(ValidateGraphTest, TheLastSettingOfAParameterWins) {
  LoadedGraph loaded = LoadGraphText(R"(<graph>
  <component name="wave" type="test/Source">
    <param name="amplitude" value="not a number"/>
    <param name="amplitude" value="3"/>
    <param name="waveform" value="sine"/>
  </component>
</graph>)",
                                     "graph.xml");
  ApplyOverrides({"wave.waveform=chirp", "wave.amplitude=4"}, loaded);
  auto checked = CheckLoaded(std::move(loaded), Catalog());
  ASSERT_THAT(checked->errors, IsEmpty());
  const auto& values = checked->result.graph->components.at(0).parameter_values;
  EXPECT_EQ(values[0], ParameterValue(4.0));
  EXPECT_EQ(values[1], ParameterValue(std::string("chirp")));
}

TEST(ValidateGraphTest, ReportsBadCommandLineValuesAtTheCommandLine) {
  LoadedGraph loaded =
      LoadGraphText(R"(<graph><component name="wave" type="test/Source"/></graph>)", "graph.xml");
  ApplyOverrides({"wave.amplitude=11", "wave.amplitdue=1"}, loaded);
  EXPECT_THAT(CheckLoaded(std::move(loaded), Catalog())->errors,
              ElementsAre("command line: error: component \"wave\" (test/Source) parameter "
                          "\"amplitude\": value 11 is out of range [0, 10] V",
                          "command line: error: component \"wave\" (test/Source) has no "
                          "parameter \"amplitdue\"; did you mean \"amplitude\"? parameters of "
                          "test/Source, nearest first: amplitude (real, V), waveform (enum)"));
}

// The component's own rules: a catalog whose test/Limits needs lower < upper, as a plugin's
// CheckParameters() would say.
class LimitsCatalog final : public ComponentCatalog {
 public:
  LimitsCatalog() {
    Limits prototype;
    internal::ComponentAccess::SetIdentity(prototype, "", "test/Limits");
    schema_ = ComponentSchema::Of(prototype, "test component", "libtest.so");
  }
  const ComponentSchema* Find(std::string_view type_name) const override {
    return type_name == "test/Limits" ? &schema_ : nullptr;
  }
  std::vector<std::string> TypeNames() const override { return {"test/Limits"}; }
  // test/Limits claims "the lower limit L": two components with one lower limit collide.
  Result<std::vector<Claim>> CheckParameters(
      std::string_view, const std::vector<ParameterValue>& values) const override {
    const double lower = std::get<double>(values[0]);
    const double upper = std::get<double>(values[1]);
    if (lower == upper) return Status::Error("the limits are equal");
    if (lower > upper) {
      return Status::Error("upper (" + FormatParameterValue(upper) +
                           ") must be greater than lower (" + FormatParameterValue(lower) + ")");
    }
    return std::vector<Claim>{
        {.resource = "the lower limit " + FormatParameterValue(lower), .parameter = "lower"}};
  }

 private:
  class Limits final : public NoStep {
   public:
    Limits() { SetPeriodicTrigger(10.0); }

   private:
    const double& lower_ = DeclareReal("lower", {.default_value = 0.0});
    const double& upper_ = DeclareReal("upper", {.default_value = 1.0});
  };
  ComponentSchema schema_;
};

TEST(ValidateGraphTest, RunsTheComponentsOwnParameterChecksAtTheLineThatSetTheParameter) {
  const LimitsCatalog catalog;
  const auto check = [&](const std::string& graph, const std::vector<std::string>& overrides) {
    LoadedGraph loaded = LoadGraphText(graph, "graph.xml");
    ApplyOverrides(overrides, loaded);
    return CheckLoaded(std::move(loaded), catalog)->errors;
  };
  const std::string graph = R"(<graph>
  <component name="limits" type="test/Limits">
    <param name="lower" value="5"/>
    <param name="upper" value="-5"/>
  </component>
</graph>)";
  EXPECT_THAT(check(graph, {}),
              ElementsAre("graph.xml:4: error: component \"limits\" (test/Limits): upper (-5) "
                          "must be greater than lower (5)"));
  EXPECT_THAT(check(graph, {"limits.upper=6"}), IsEmpty());
  EXPECT_THAT(check(graph, {"limits.upper=-6"}),
              ElementsAre("command line: error: component \"limits\" (test/Limits): upper (-6) "
                          "must be greater than lower (5)"));
  // A message that names no parameter points at the component.
  EXPECT_THAT(check(graph, {"limits.upper=5"}),
              ElementsAre("graph.xml:2: error: component \"limits\" (test/Limits): the limits "
                          "are equal"));
  // Values that fail their declared checks are reported as such, without the component's rules.
  EXPECT_THAT(check(graph, {"limits.upper=high"}), ElementsAre(HasSubstr("parameter \"upper\": ")));
}

TEST(ValidateGraphTest, RefusesTwoComponentsThatClaimOneResourceNamingBoth) {
  const LimitsCatalog catalog;
  const auto check = [&](const std::string& graph) {
    return CheckLoaded(LoadGraphText(graph, "graph.xml"), catalog)->errors;
  };
  EXPECT_THAT(check(R"(<graph>
  <component name="a" type="test/Limits">
    <param name="lower" value="-1"/>
  </component>
  <component name="b" type="test/Limits"/>
  <component name="c" type="test/Limits">
    <param name="lower" value="-1"/>
  </component>
</graph>)"),
              ElementsAre("graph.xml:7: error: component \"c\" (test/Limits) claims the lower "
                          "limit -1 (parameter \"lower\"), which component \"a\" (test/Limits) "
                          "claims at graph.xml:3 (parameter \"lower\"); only one component may "
                          "have it"));
  // A claim made by a default points at the component.
  EXPECT_THAT(check(R"(<graph>
  <component name="a" type="test/Limits"/>
  <component name="b" type="test/Limits"/>
</graph>)"),
              ElementsAre(StartsWith("graph.xml:3: error: component \"b\" (test/Limits) claims "
                                     "the lower limit 0 (parameter \"lower\"), which component "
                                     "\"a\" (test/Limits) claims at graph.xml:2 ")));
}

// ---- Triggers and rates ----

TEST(ValidateGraphTest, RefusesARateOnAnInputTriggeredComponent) {
  EXPECT_THAT(Errors(R"(<graph>
  <component name="gain" type="test/Gain" rate="10">
    <input port="in" topic="x"/>
  </component>
</graph>)"),
              ElementsAre("graph.xml:2: error: component \"gain\" (test/Gain) runs when input "
                          "\"in\" receives a sample, so it takes no rate; remove rate"));
  auto checked = Check(R"(<graph>
  <component name="gain" type="test/Gain"><input port="in" topic="x"/></component>
</graph>)");
  ASSERT_TRUE(checked->result.graph.has_value());
  EXPECT_EQ(checked->result.graph->components[0].rate_hz, 0.0);
}

TEST(ValidateGraphTest, NeedsARateForAPeriodicComponentWithoutADefault) {
  EXPECT_THAT(Errors(R"(<graph><component name="clock" type="test/Unclocked"/></graph>)"),
              ElementsAre("graph.xml:1: error: component \"clock\" (test/Unclocked): component "
                          "type test/Unclocked (plugin libtest.so) declares no default rate; set "
                          "rate"));
  auto checked = Check(R"(<graph><component name="c" type="test/Unclocked" rate="25"/></graph>)");
  ASSERT_TRUE(checked->result.graph.has_value());
  EXPECT_EQ(checked->result.graph->components[0].rate_hz, 25.0);
}

TEST(ValidateGraphTest, RefusesUnusableDefaultRatesNamingTheTypeAndPlugin) {
  EXPECT_THAT(Check(R"(<graph>
  <component name="fast" type="test/TooFast"/>
  <component name="back" type="test/Backwards"/>
</graph>)",
                    MistakesCatalog())
                  ->errors,
              ElementsAre("graph.xml:2: error: component \"fast\" (test/TooFast): component type "
                          "test/TooFast (plugin libtest.so) declares an unusable default rate: "
                          "rate 1e+12 Hz is out of range [1e-06, 1e+06] Hz (a period from 1 us "
                          "to 11.6 days); set rate",
                          "graph.xml:3: error: component \"back\" (test/Backwards): component "
                          "type test/Backwards (plugin libtest.so) declares an unusable default "
                          "rate: rate -1 Hz is out of range [1e-06, 1e+06] Hz (a period from 1 "
                          "us to 11.6 days); set rate"));
  // The graph's rate replaces the default, which then does not matter.
  auto checked = Check(R"(<graph><component name="fast" type="test/TooFast" rate="1e6"/></graph>)",
                       MistakesCatalog());
  ASSERT_TRUE(checked->result.graph.has_value());
  EXPECT_EQ(checked->result.graph->components[0].rate_hz, 1e6);
}

TEST(ValidateGraphTest, RefusesDefaultsThatTheirOwnDeclarationRefuses) {
  // floor's default is -inf but floor does not allow infinity: a graph could not write it back.
  EXPECT_THAT(
      Check(R"(<graph><component name="b" type="test/BadDefaults"/></graph>)", MistakesCatalog())
          ->errors,
      ElementsAre("graph.xml:1: error: component \"b\" (test/BadDefaults) parameter "
                  "\"floor\": the default that component type test/BadDefaults (plugin "
                  "libtest.so) declares is unusable: value \"-inf\" is not a finite real "
                  "number; set the parameter",
                  "graph.xml:1: error: component \"b\" (test/BadDefaults) parameter "
                  "\"gain\": the default that component type test/BadDefaults (plugin "
                  "libtest.so) declares is unusable: value 5 is out of range [0, 1]; set "
                  "the parameter",
                  "graph.xml:1: error: component \"b\" (test/BadDefaults) parameter "
                  "\"weights\": the default that component type test/BadDefaults (plugin "
                  "libtest.so) declares is unusable: element 2 of real[] \"1, nan\": "
                  "value \"nan\" is not a finite real number; set the parameter"));
  // Set in the graph, they are checked as any value: infinity only where it is allowed.
  EXPECT_THAT(Check(R"(<graph><component name="b" type="test/BadDefaults">
  <param name="floor" value="-inf"/>
  <param name="ceiling" value="-inf"/>
  <param name="gain" value="nan"/>
  <param name="weights" value="1 inf"/>
</component></graph>)",
                    MistakesCatalog())
                  ->errors,
              ElementsAre("graph.xml:2: error: component \"b\" (test/BadDefaults) parameter "
                          "\"floor\": value \"-inf\" is not a finite real number",
                          "graph.xml:4: error: component \"b\" (test/BadDefaults) parameter "
                          "\"gain\": value \"nan\" is not a finite real number",
                          "graph.xml:5: error: component \"b\" (test/BadDefaults) parameter "
                          "\"weights\": element 2 of real[] \"1 inf\": value \"inf\" is not a "
                          "finite real number"));
  auto checked = Check(R"(<graph><component name="b" type="test/BadDefaults">
  <param name="floor" value="0"/>
  <param name="gain" value="1"/>
  <param name="weights" value=""/>
</component></graph>)",
                       MistakesCatalog());
  ASSERT_THAT(checked->errors, IsEmpty());
  // ceiling's default is infinite, as it may be.
  EXPECT_EQ(checked->result.graph->components[0].parameter_values[1],
            ParameterValue(std::numeric_limits<double>::infinity()));
}

// ---- The graph and its executor ----

TEST(ValidateGraphTest, RefusesAGraphWithoutComponentsAtItsGraphElement) {
  EXPECT_THAT(Errors("<?xml version=\"1.0\"?>\n<!-- nothing yet -->\n<graph name=\"empty\">\n"
                     "  <topic name=\"t\"/>\n</graph>\n"),
              ElementsAre("graph.xml:3: error: the graph has no components, so a run would do "
                          "nothing; add a <component>, or an <include> of a file that has some"));
  EXPECT_THAT(Errors(GraphSpec{.file = "coded.cpp"}),
              ElementsAre("coded.cpp: error: the graph has no components, so a run would do "
                          "nothing; add a <component>, or an <include> of a file that has some"));
}

TEST(ValidateGraphTest, RefusesExecutorCpusTheMachineDoesNotHave) {
  const std::string graph = R"(<graph>
  <executor priority="10" cpus="1 64 0 3 2 64"/>
  <component name="c" type="test/Unclocked" rate="1"/>
</graph>)";
  const LoadedGraph loaded = LoadGraphText(graph, "graph.xml");
  const auto errors = [&](const std::vector<int>& available) {
    std::vector<std::string> messages;
    for (const auto& error : ValidateGraph(loaded.graph, Catalog(), available).errors) {
      messages.push_back(error.ToString());
    }
    return messages;
  };
  EXPECT_THAT(errors({0, 1}),
              ElementsAre("graph.xml:2: error: <executor>: CPUs 2, 3, 64 are not available to "
                          "this process; it may run on CPUs 0, 1"));
  EXPECT_THAT(errors({0, 1, 2, 3, 5, 7, 8, 9, 10}),
              ElementsAre("graph.xml:2: error: <executor>: CPU 64 is not available to this "
                          "process; it may run on CPUs 0-3, 5, 7-10"));
  EXPECT_THAT(errors({0, 1, 2, 3, 64}), IsEmpty());
  // Unknown (sched_getaffinity failed): the executor finds out when it runs.
  EXPECT_THAT(errors({}), IsEmpty());
}

TEST(ValidateGraphTest, ExecutorCpusMustBeAvailableOnThisMachine) {
  const std::vector<int> available = AvailableCpus();
  ASSERT_THAT(available, Not(IsEmpty()));
  const std::string missing = std::to_string(available.back() + 1);
  const LoadedGraph loaded = LoadGraphText(R"(<graph>
  <executor cpus=")" + std::to_string(available.front()) +
                                               " " + missing + R"("/>
  <component name="c" type="test/Unclocked" rate="1"/>
</graph>)",
                                           "graph.xml");
  const ValidationResult result = ValidateGraph(loaded.graph, Catalog());
  ASSERT_THAT(result.errors, SizeIs(1));
  EXPECT_THAT(result.errors[0].ToString(),
              AllOf(HasSubstr("graph.xml:2: error: <executor>: CPU " + missing +
                              " is not available to this process; it may run on CPUs " +
                              std::to_string(available.front())),
                    Not(HasSubstr(", " + missing))));
}

TEST(ValidateGraphTest, ChecksTheValuesOfGraphsBuiltInCode) {
  GraphSpec graph{.name = "coded", .file = "coded.cpp", .domain_id = 233};
  graph.executor = {.priority = -1, .cpus = {-3}, .where = {"coded.cpp", 5}};
  graph.components.push_back(
      {.name = "wave", .type = "test/Source", .rate_hz = -5.0, .where = {"coded.cpp", 7}});
  graph.components.push_back({.name = "wave", .type = "test/Source", .where = {"coded.cpp", 8}});
  graph.topics.push_back(
      {.name = "t", .qos = {.depth = 0, .deadline_ns = -1}, .where = {"coded.cpp", 9}});
  graph.topics.push_back({.name = "t", .where = {"coded.cpp", 10}});
  EXPECT_THAT(Errors(graph),
              ElementsAre("coded.cpp: error: domain 233 is out of range [0, 232]",
                          "coded.cpp:5: error: <executor>: priority -1 is out of range [0, 99] "
                          "(SCHED_FIFO 1..99; 0: normal scheduling)",
                          "coded.cpp:5: error: <executor>: CPU -3 is not a CPU number (>= 0)",
                          "coded.cpp:9: error: topic \"t\": depth 0 is out of range [1, "
                          "2147483647]",
                          "coded.cpp:9: error: topic \"t\": deadline -1e-06 ms is negative (0 "
                          "means no deadline)",
                          "coded.cpp:10: error: topic \"t\" is declared twice; first at "
                          "coded.cpp:9",
                          "coded.cpp:7: error: component \"wave\" (test/Source): rate -5 Hz is "
                          "out of range [1e-06, 1e+06] Hz (a period from 1 us to 11.6 days)",
                          "coded.cpp:8: error: duplicate component \"wave\"; first defined at "
                          "coded.cpp:7"));
}

TEST(ValidateGraphTest, ChecksComponentAndTopicNames) {
  GraphSpec graph{.file = "coded.cpp"};
  graph.components.push_back({.name = "my pid", .type = "test/Source", .where = {"f", 1}});
  graph.components.push_back({.name = "2nd", .type = "test/Source", .where = {"f", 2}});
  graph.components.push_back({.name = "", .type = "test/Source", .where = {"f", 3}});
  graph.components.push_back({.name = "ok_name",
                              .type = "test/Source",
                              .bindings = {{.port = "out",
                                            .topic = "a b",
                                            .direction = PortDirection::kOutput,
                                            .where = {"f", 5}}},
                              .where = {"f", 4}});
  graph.topics.push_back({.name = "/absolute", .where = {"f", 6}});
  graph.topics.push_back({.name = "a//b", .where = {"f", 7}});
  graph.topics.push_back({.name = "robot/neck/command_2", .where = {"f", 8}});
  graph.topics.push_back({.name = "plexus/diagnostics", .where = {"f", 9}});
  const std::string rule =
      " is not valid: use letters, digits and _ in segments separated by "
      "single /";
  EXPECT_THAT(Errors(graph),
              ElementsAre("f:6: error: topic name \"/absolute\"" + rule,
                          "f:7: error: topic name \"a//b\"" + rule,
                          "f:9: error: topic name \"plexus/diagnostics\" is reserved: topics "
                          "under plexus/ are the host's own (diagnostics, log)",
                          "f:1: error: component name \"my pid\" is not valid: use letters, "
                          "digits and _, not starting with a digit",
                          HasSubstr("f:2: error: component name \"2nd\" is not valid"),
                          HasSubstr("f:3: error: component name \"\" is not valid"),
                          "f:5: error: topic name \"a b\"" + rule));
}

// ---- Ports ----

TEST(ValidateGraphTest, ReportsUnknownPortsListingThePorts) {
  EXPECT_THAT(Errors(R"(<graph>
  <component name="pid" type="test/Pid">
    <input port="reference" topic="r"/>
    <input port="measurement" topic="m"/>
    <output port="comand" topic="u"/>
  </component>
</graph>)"),
              ElementsAre("graph.xml:5: error: component \"pid\" (test/Pid) has no port "
                          "\"comand\"; did you mean \"command\"? ports of pid: reference (input, "
                          "plexus::msg::Scalar), measurement (input, plexus::msg::Scalar), "
                          "command (output, plexus::msg::Scalar)"));
}

TEST(ValidateGraphTest, ReportsAPortBoundInTheWrongDirection) {
  EXPECT_THAT(Errors(R"(<graph>
  <component name="pid" type="test/Pid">
    <output port="reference" topic="r"/>
    <input port="measurement" topic="m"/>
    <input port="command" topic="u"/>
  </component>
</graph>)"),
              ElementsAre("graph.xml:3: error: component \"pid\" (test/Pid): port \"reference\" "
                          "is an input (plexus::msg::Scalar) but is bound with <output>; bind it "
                          "with <input>",
                          "graph.xml:5: error: component \"pid\" (test/Pid): port \"command\" is "
                          "an output (plexus::msg::Scalar) but is bound with <input>; bind it "
                          "with <output>",
                          // The misbound reference counts as unbound.
                          "graph.xml:2: error: component \"pid\" (test/Pid): required input "
                          "\"reference\" (plexus::msg::Scalar) is not bound to a topic"));
}

TEST(ValidateGraphTest, ReportsAPortBoundTwice) {
  EXPECT_THAT(Errors(R"(<graph>
  <component name="wave" type="test/Source">
    <output port="out" topic="a"/>
    <output port="out" topic="b"/>
  </component>
</graph>)"),
              ElementsAre("graph.xml:4: error: component \"wave\" (test/Source): port \"out\" is "
                          "bound twice: to topic \"a\" at graph.xml:3 and to topic \"b\""));
}

TEST(ValidateGraphTest, ReportsRequiredInputsThatAreNotBound) {
  EXPECT_THAT(Errors(R"(<graph>
  <component name="sink" type="test/Sink"/>
  <component name="listener" type="test/Listener"/>
</graph>)"),
              ElementsAre("graph.xml:2: error: component \"sink\" (test/Sink): required input "
                          "\"in\" (plexus::msg::Scalar) is not bound to a topic",
                          "graph.xml:3: error: component \"listener\" (test/Listener): input "
                          "\"event\" (plexus::msg::Scalar) is not bound to a topic; the "
                          "component runs only when it receives a sample"));
  // The optional "aux" may stay unbound, and a topic without a writer in the graph is fed over
  // DDS from another process.
  auto checked = Check(R"(<graph>
  <component name="sink" type="test/Sink"><input port="in" topic="remote/value"/></component>
</graph>)");
  ASSERT_TRUE(checked->result.graph.has_value());
  ASSERT_THAT(checked->result.graph->topics, SizeIs(1));
  EXPECT_FALSE(checked->result.graph->topics[0].writer.has_value());
}

TEST(ValidateGraphTest, ReportsATopicThatNothingCanFeed) {
  EXPECT_THAT(Errors(R"(<graph>
  <topic name="local" export="false"/>
  <component name="sink" type="test/Sink"><input port="in" topic="local"/></component>
</graph>)"),
              ElementsAre("graph.xml:2: error: topic \"local\" has readers (sink.in) but no "
                          "writer in the graph, and export=\"false\" keeps it off DDS, so "
                          "nothing can feed it"));
}

// ---- Topics ----

TEST(ValidateGraphTest, ReportsTypeMismatchesNamingBothPortsAndTypes) {
  EXPECT_THAT(Errors(R"(<graph>
  <component name="vector" type="test/VectorSource"><output port="out" topic="u"/></component>
  <component name="sink" type="test/Sink">
    <input port="in" topic="u"/>
    <input port="aux" topic="u"/>
  </component>
  <component name="sink2" type="test/Sink">
    <input port="in" topic="remote"/>
    <input port="aux" topic="remote"/>
  </component>
</graph>)"),
              ElementsAre("graph.xml:9: error: topic \"remote\": sink2.in reads "
                          "plexus::msg::Scalar but sink2.aux reads plexus::msg::Vector3",
                          "graph.xml:4: error: topic \"u\": vector.out writes "
                          "plexus::msg::Vector3 but sink.in reads plexus::msg::Scalar"));
}

TEST(ValidateGraphTest, ComparesTypesByNameNotByAddress) {
  // A plugin has its own TypeSupport instance for a type that the host also knows.
  static const TypeSupport plugin_scalar = TypeSupportFor<msg::Scalar>();
  TestCatalog catalog;
  ComponentSchema sink = *Catalog().Find("test/Sink");
  sink.type_name = "plugin/Sink";
  sink.ports[0].type = &plugin_scalar;
  catalog.Add(sink);
  auto checked = Check(R"(<graph>
  <component name="wave" type="test/Source"><output port="out" topic="x"/></component>
  <component name="sink" type="plugin/Sink"><input port="in" topic="x"/></component>
</graph>)",
                       catalog);
  EXPECT_THAT(checked->errors, IsEmpty());
}

TEST(ValidateGraphTest, ReportsTwoWritersOnOneTopic) {
  EXPECT_THAT(Errors(R"(<graph>
  <component name="a" type="test/Source"><output port="out" topic="x"/></component>
  <component name="b" type="test/Source"><output port="out" topic="x"/></component>
  <component name="sink" type="test/Sink"><input port="in" topic="x"/></component>
</graph>)"),
              ElementsAre("graph.xml:3: error: topic \"x\" has two writers: a.out (graph.xml:2) "
                          "and b.out (graph.xml:3); a topic has one writer"));
}

// A recorder's input takes any type and any number of topics (AnyInputs).
TestCatalog CatalogWithRecorder() {
  TestCatalog catalog;
  catalog.Add({.type_name = "test/Recorder",
               .trigger = {.kind = Trigger::Kind::kPeriodic, .rate_hz = 10.0},
               .ports = {PortSchema{.name = "in",
                                    .direction = PortDirection::kInput,
                                    .required = false,
                                    .direct_feedthrough = false,
                                    .any_type = true}}});
  catalog.Add(
      {.type_name = "test/BadTrigger",
       .trigger = {.kind = Trigger::Kind::kInput, .input = "in"},
       .ports = {PortSchema{.name = "in", .direction = PortDirection::kInput, .any_type = true}}});
  return catalog;
}

TEST(ValidateGraphTest, APortOfAnyTypeTakesEachTopicOnce) {
  const TestCatalog catalog = CatalogWithRecorder();
  auto checked = Check(R"(<graph>
  <component name="wave" type="test/Source"><output port="out" topic="s"/></component>
  <component name="vector" type="test/VectorSource"><output port="out" topic="v"/></component>
  <component name="sink" type="test/Sink"><input port="in" topic="remote"/></component>
  <component name="recorder" type="test/Recorder">
    <input port="in" topic="s"/>
    <input port="in" topic="v"/>
    <input port="in" topic="remote"/>
  </component>
</graph>)",
                       catalog);
  ASSERT_THAT(checked->errors, IsEmpty());
  const auto& topics = checked->result.graph->topics;
  ASSERT_THAT(topics, SizeIs(3));
  EXPECT_EQ(topics[0].name, "remote");
  EXPECT_EQ(topics[0].type->name, "plexus::msg::Scalar");  // from sink.in, fed over DDS
  EXPECT_EQ(topics[1].name, "s");
  EXPECT_EQ(topics[1].type->name, "plexus::msg::Scalar");
  EXPECT_EQ(topics[2].name, "v");
  EXPECT_EQ(topics[2].type->name, "plexus::msg::Vector3");
  ASSERT_THAT(topics[2].readers, SizeIs(1));
  EXPECT_EQ(topics[2].readers[0].component, "recorder");

  EXPECT_THAT(Check(R"(<graph>
  <component name="wave" type="test/Source"><output port="out" topic="s"/></component>
  <component name="recorder" type="test/Recorder">
    <input port="in" topic="s"/>
    <input port="in" topic="s"/>
    <input port="in" topic="elsewhere"/>
  </component>
  <component name="bad" type="test/BadTrigger"><input port="in" topic="s"/></component>
</graph>)",
                    catalog)
                  ->errors,
              ElementsAre("graph.xml:5: error: component \"recorder\" (test/Recorder): port "
                          "\"in\" is bound twice: to topic \"s\" at graph.xml:4 and to topic "
                          "\"s\"",
                          "graph.xml:8: error: component type test/BadTrigger triggers on input "
                          "\"in\", a port of any type, which may take several topics and so "
                          "cannot trigger",
                          "graph.xml:6: error: topic \"elsewhere\" is used only by ports of any "
                          "type (recorder.in), so its type is unknown; a topic fed over DDS "
                          "needs a reader of its type in the graph"));
}

// ---- Loops and order ----

TEST(ValidateGraphTest, ReportsAFeedbackLoopWithoutADelay) {
  EXPECT_THAT(Errors(R"(<graph>
  <component name="reference" type="test/Source"><output port="out" topic="r"/></component>
  <component name="pid" type="test/Pid">
    <input port="reference" topic="r"/>
    <input port="measurement" topic="y"/>
    <output port="command" topic="u"/>
  </component>
  <component name="plant" type="test/Plant">
    <param name="gain" value="1"/>
    <input port="u" topic="u"/>
    <output port="y" topic="y"/>
  </component>
</graph>)"),
              ElementsAre("graph.xml:3: error: feedback loop without a delay: pid -> plant -> "
                          "pid (topics \"u\", \"y\"); every input on the loop is direct "
                          "feedthrough, so no order within one tick can run it. Insert a "
                          "one-step delay (component type std/Delay) on one of these topics"));
}

TEST(ValidateGraphTest, ReportsEachLoopOnceAndSelfLoops) {
  EXPECT_THAT(Errors(R"(<graph>
  <component name="echo" type="test/Gain">
    <input port="in" topic="e"/>
    <output port="out" topic="e"/>
  </component>
  <component name="a" type="test/Gain"><input port="in" topic="ba"/><output port="out" topic="ab"/></component>
  <component name="b" type="test/Gain"><input port="in" topic="ab"/><output port="out" topic="ba"/></component>
  <component name="downstream" type="test/Sink"><input port="in" topic="ab"/></component>
</graph>)"),
              ElementsAre(HasSubstr("graph.xml:2: error: feedback loop without a delay: echo -> "
                                    "echo (topics \"e\")"),
                          HasSubstr("graph.xml:6: error: feedback loop without a delay: a -> b "
                                    "-> a (topics \"ab\", \"ba\")")));
}

TEST(ValidateGraphTest, OrdersWritersBeforeFeedthroughReadersDeterministically) {
  auto checked = Check(R"(<graph>
  <component name="sink" type="test/Sink"><input port="in" topic="g2"/></component>
  <component name="gain2" type="test/Gain"><input port="in" topic="g1"/><output port="out" topic="g2"/></component>
  <component name="other" type="test/Source"><output port="out" topic="unused"/></component>
  <component name="gain1" type="test/Gain"><input port="in" topic="s"/><output port="out" topic="g1"/></component>
  <component name="source" type="test/Source"><output port="out" topic="s"/></component>
  <component name="delay" type="test/Delay"><input port="in" topic="g2"/><output port="out" topic="d"/></component>
</graph>)");
  ASSERT_TRUE(checked->result.graph.has_value()) << checked->errors.front();
  // "other" and "delay" depend on nothing within the tick and keep their graph order among the
  // components that are ready.
  EXPECT_THAT(Order(*checked->result.graph),
              ElementsAre("other", "source", "gain1", "gain2", "sink", "delay"));
}

// ---- All at once, and nasty input ----

TEST(ValidateGraphTest, ReportsEveryProblemAtOnce) {
  const std::vector<std::string> errors = Errors(R"(<graph>
  <component name="pid" type="test/Pid">
    <param name="kp" value="x"/>
    <output port="command" topic="u"/>
  </component>
  <component name="mystery" type="test/Mystery"/>
  <component name="sink" type="test/Sink" rate="5">
    <input port="in" topic="u2"/>
    <input port="aux" topic="u"/>
  </component>
</graph>)");
  EXPECT_THAT(errors,
              ElementsAre(HasSubstr("graph.xml:3: error: component \"pid\" (test/Pid) parameter "
                                    "\"kp\""),
                          HasSubstr("graph.xml:6: error: component \"mystery\" (test/Mystery): "
                                    "unknown component type"),
                          HasSubstr("graph.xml:9: error: topic \"u\": pid.command writes "
                                    "plexus::msg::Scalar but sink.aux reads "
                                    "plexus::msg::Vector3"),
                          HasSubstr("graph.xml:2: error: component \"pid\" (test/Pid): required "
                                    "input \"reference\""),
                          HasSubstr("graph.xml:2: error: component \"pid\" (test/Pid): required "
                                    "input \"measurement\"")));
}

TEST(ValidateGraphTest, NeverCrashesOnOddGraphsAndSchemas) {
  EXPECT_THAT(Errors(GraphSpec{}), ElementsAre(HasSubstr("the graph has no components")));
  const ValidationResult empty = ValidateGraph(GraphSpec{}, EmptyCatalog());
  EXPECT_FALSE(empty.graph.has_value());

  // A schema whose ports lack a type and whose trigger names no port: reported, not a crash.
  TestCatalog catalog;
  ComponentSchema odd{
      .type_name = "odd/Thing",
      .trigger = {.kind = Trigger::Kind::kInput, .input = "missing"},
      .ports = {PortSchema{.name = "in", .direction = PortDirection::kInput, .required = false},
                PortSchema{.name = "out", .direction = PortDirection::kOutput}}};
  catalog.Add(odd);
  auto checked = Check(R"(<graph>
  <component name="odd" type="odd/Thing"><input port="in" topic="x"/></component>
  <component name="sink" type="test/Sink"><input port="in" topic="x"/></component>
</graph>)",
                       catalog);
  EXPECT_THAT(checked->errors,
              ElementsAre("graph.xml:2: error: component type odd/Thing triggers on input "
                          "\"missing\", which it does not declare",
                          "graph.xml:2: error: component type odd/Thing declares port \"in\" "
                          "without a type"));
  // Listing such a port is no crash either.
  EXPECT_THAT(Check(R"(<graph>
  <component name="odd" type="odd/Thing"><output port="nope" topic="x"/></component>
</graph>)",
                    catalog)
                  ->errors,
              ElementsAre(HasSubstr("triggers on input"),
                          "graph.xml:2: error: component \"odd\" (odd/Thing) has no port "
                          "\"nope\"; ports of odd: in (input, <no type>), out (output, <no "
                          "type>)"));
}

// ---- Hosts: a partitioned graph (docs/graph-format.md, "<host>") ----

// A source on "robot", a P controller and its sink on "pc", as a robot split over two machines.
constexpr const char* kPartitioned = R"(<graph>
  <host name="robot"/>
  <host name="pc"/>
  <component name="wave" type="test/Source" host="robot"><output port="out" topic="s"/></component>
  <component name="gain" type="test/Gain" host="pc">
    <input port="in" topic="s"/><output port="out" topic="g"/>
  </component>
  <component name="sink" type="test/Sink" host="pc"><input port="in" topic="g"/></component>
</graph>)";

TEST(ValidateGraphTest, ResolvesAPartitionedGraphAndSaysWhereEachComponentRuns) {
  auto checked = Check(kPartitioned);
  ASSERT_THAT(checked->errors, IsEmpty());
  const std::string described =
      DescribeResolvedGraph(checked->loaded.graph, *checked->result.graph);
  EXPECT_THAT(described, HasSubstr("  hosts: robot, pc\n"));
  EXPECT_THAT(described, HasSubstr("  wave (test/Source), on host robot, every 10 ms"));
  EXPECT_THAT(described, HasSubstr("  gain (test/Gain), on host pc, on input \"in\""));
}

TEST(ValidateGraphTest, RefusesUndeclaredHostsAndUnplacedComponentsListingTheHosts) {
  EXPECT_THAT(Errors(R"(<graph>
  <host name="robot"/>
  <host name="pc"/>
  <host name="lap top"/>
  <component name="wave" type="test/Source" host="robto"><output port="out" topic="s"/></component>
  <component name="sink" type="test/Sink"><input port="in" topic="s"/></component>
  <component name="other" type="test/Sink" host="pc"><input port="in" topic="s"/></component>
</graph>)"),
              ElementsAre("graph.xml:4: error: host name \"lap top\" is not valid: use letters, "
                          "digits, _ and -",
                          "graph.xml:5: error: component \"wave\" (test/Source) is placed on "
                          "undeclared host \"robto\"; did you mean \"robot\"? declared hosts: "
                          "robot, pc, lap top",
                          "graph.xml:6: error: component \"sink\" (test/Sink) is on no host, but "
                          "the graph is partitioned; give it host=\"...\" (or its <include>); "
                          "declared hosts: robot, pc, lap top",
                          "graph.xml:2: error: host \"robot\" has no components; place some on it "
                          "or remove the <host>",
                          "graph.xml:4: error: host \"lap top\" has no components; place some on "
                          "it or remove the <host>"));
  // A host without any <host>: the declarations are what catches a misspelt one.
  EXPECT_THAT(Errors(R"(<graph>
  <component name="wave" type="test/Source" host="robot"/>
</graph>)"),
              ElementsAre("graph.xml:2: error: component \"wave\" (test/Source) is placed on "
                          "undeclared host \"robot\"; the graph declares no hosts; declare each "
                          "with <host name=...>"));
}

TEST(ValidateGraphTest, RefusesCrossHostTopicsThatCannotGoOverDdsNamingBothSides) {
  const TestCatalog catalog = CatalogWithRecorder();
  auto checked = Check(R"(<graph>
  <host name="robot"/>
  <host name="pc"/>
  <topic name="s" export="false"/>
  <topic name="fast" deadline_ms="5"/>
  <component name="wave" type="test/Source" host="robot"><output port="out" topic="s"/></component>
  <component name="sink" type="test/Sink" host="pc"><input port="in" topic="s"/></component>
  <component name="local" type="test/Sink" host="robot"><input port="in" topic="s"/></component>
  <component name="slow" type="test/Source" host="robot" rate="100">
    <output port="out" topic="fast"/>
  </component>
  <component name="recorder" type="test/Recorder" host="pc"><input port="in" topic="fast"/></component>
</graph>)",
                       catalog);
  EXPECT_THAT(
      checked->errors,
      ElementsAre("graph.xml:12: error: topic \"fast\" goes from slow.out (host robot) to "
                  "recorder.in (host pc), whose readers on host pc are all ports of any type, "
                  "so that part cannot know the type to read it as; add a reader of type "
                  "plexus::msg::Scalar on host pc or place them with the writer",
                  "graph.xml:5: error: topic \"fast\" goes from slow.out (host robot) to "
                  "recorder.in (host pc): its deadline 5 ms is shorter than the writer's period "
                  "10 ms, so the readers would never get a sample in time; make the deadline at "
                  "least the period",
                  "graph.xml:4: error: topic \"s\" goes from wave.out (host robot) to sink.in "
                  "(host pc), but export=\"false\" keeps it off DDS; remove export or place both "
                  "on one host"));
  // The same graph on one host is valid: in one process the topics never meet DDS.
  std::string whole = R"(<graph>
  <topic name="s" export="false"/>
  <component name="wave" type="test/Source"><output port="out" topic="s"/></component>
  <component name="sink" type="test/Sink"><input port="in" topic="s"/></component>
</graph>)";
  EXPECT_THAT(Check(whole)->errors, IsEmpty());
}

}  // namespace
}  // namespace plexus::graph
