// Google Benchmark of the pneumatic hand's estimation and control at 100 Hz (docs/performance.md,
// "The pneumatic hand"; issue 15: "the estimation and control of all 12 DOF at 100 Hz cost well
// under 5 % of a core").
//
// The graph is configs/hand/closed_loop.xml itself, read with the host's graph loader (includes
// and their <set>s applied), so every component has the parameters a user's run gives it. Each
// component the benchmark knows (the simulated hand, the references, the five
// orientation/FingerMekf, hand/JointAngles, hand/TrackingControl) runs in the SDK's component
// harness with those parameters; the others (the interlock, std/Watchdog) are left out, so the
// controller's `safe` input stays silent as in a healthy run. Samples move between harnesses along
// the graph's topics, each new sample once, as the executor's in-process hop delivers it.
//
// Lockstep at 1 kHz like the executor: a component with a rate steps when its period is due, one
// without (the filters and hand/JointAngles, input-triggered) in every tick in which one of its
// inputs got a sample, in the order references, hand, filters, joint angles, controller. So the
// filters work on the simulated hand's IMU samples as its fingers move under the controller's
// pressures: noise, bias, the magnetometer, every plausibility check decided on real data.
//
// BM_HandCycle: 3 s of graph time first (the filters' initialisation, the hand reaching its pose),
//   then an iteration is one 10 ms cycle. Timed with the steady clock around each measured step
//   alone (the harness's sample copies are not the components' cost). Counters: median_ns and
//   p99_ns (the five filters + joint angles + controller, per cycle), mekf_ns (the five filters
//   together), joint_angles_ns, control_ns (their medians: the stages alone), core_percent (the
//   share of one core at 100 Hz: 100 * 100 * median_ns / 1e9) and estimate_error_deg (mean
//   |estimated - true joint angle| over the 11 measured DOF at the end, which shows that the
//   filters tracked the hand). Estimates that stop, or an error over 10 deg, fail the benchmark
//   (SkipWithError), so the figures are never of a broken cycle.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/latency_stats.h"
#include "graph/graph_xml.h"
#include "hand/joint_angles/joint_angles.h"
#include "hand/simulated_hand/simulated_hand.h"
#include "hand/tracking_control/tracking_control.h"
#include "orientation/finger_mekf_filter/finger_mekf_filter.h"
#include "plexus/testing/component_harness.h"
#include "std/signal_source/signal_source.h"

namespace plexus::bench {
namespace {

using testing::ComponentHarness;

constexpr TimeNs kTickNs = 1'000'000;    // the simulated hand's 1 kHz
constexpr TimeNs kCycleNs = 10'000'000;  // the controller's 100 Hz
constexpr TimeNs kWarmUpNs = 3'000'000'000;
constexpr double kControlRateHz = 100;
constexpr double kMaxEstimateErrorDeg = 10;

// The stages a cycle is timed by; kNone: run, not timed.
enum class Stage { kNone, kMekf, kJointAngles, kControl };

// Component types the benchmark runs, in the order a tick steps them, and their stage.
struct KnownType {
  const char* type;
  Stage stage;
  std::function<std::unique_ptr<Component>()> make;
};
const std::vector<KnownType>& KnownTypes() {
  static const std::vector<KnownType> types = {
      {"std/SignalSource", Stage::kNone,
       [] { return std::make_unique<std_blocks::SignalSource>(); }},
      {"hand/SimulatedHand", Stage::kNone, [] { return std::make_unique<hand::SimulatedHand>(); }},
      {"orientation/FingerMekf", Stage::kMekf,
       [] { return std::make_unique<orientation::FingerMekfComponent>(); }},
      {"hand/JointAngles", Stage::kJointAngles,
       [] { return std::make_unique<hand::JointAngles>(); }},
      {"hand/TrackingControl", Stage::kControl,
       [] { return std::make_unique<hand::TrackingControl>(); }},
  };
  return types;
}

const PortBase* FindPort(Component& component, const std::string& name) {
  for (const auto& port : component.ports()) {
    if (port->name() == name) return port.get();
  }
  return nullptr;
}

// Copies the newest sample of `from`'s output to `to`'s input, of the port's message type.
using Copy = void (*)(ComponentHarness& from, const std::string& output, ComponentHarness& to,
                      const std::string& input);
template <typename T>
void CopyAs(ComponentHarness& from, const std::string& output, ComponentHarness& to,
            const std::string& input) {
  to.Feed<T>(input, from.Latest<T>(output));
}
template <typename... T>
Copy CopyFor(const TypeSupport* type) {
  Copy copy = nullptr;
  ((type == &TypeSupportFor<T>() ? (copy = &CopyAs<T>, 0) : 0), ...);
  return copy;
}

class HandCycleRig {
 public:
  HandCycleRig() {
    graph::LoadedGraph loaded = graph::LoadGraphFile(PLEXUS_HAND_CONFIG_DIR "/closed_loop.xml");
    for (const graph::Diagnostic& error : loaded.errors) Fail(error.ToString());
    for (const KnownType& known : KnownTypes()) {
      for (const graph::ComponentSpec& spec : loaded.graph.components) {
        if (spec.type == known.type) Add(spec, known);
      }
    }
    Connect(loaded.graph);
    for (Node& node : nodes_) Check(node.harness->Start(), node.harness->component().name());
    for (Node& node : nodes_) {
      if (node.harness->component().name() == "joint_angles") joint_angles_ = &node;
      if (node.harness->component().name() == "hand") hand_ = &node;
    }
    if (joint_angles_ == nullptr || hand_ == nullptr) Fail("no hand or joint_angles component");
  }

  const std::string& error() const { return error_; }

  struct CycleTimes {
    std::int64_t mekf_ns = 0;
    std::int64_t joint_angles_ns = 0;
    std::int64_t control_ns = 0;
    std::int64_t total() const { return mekf_ns + joint_angles_ns + control_ns; }
  };
  CycleTimes Cycle() {
    CycleTimes times;
    for (TimeNs end = now_ + kCycleNs; now_ < end; now_ += kTickNs) Tick(times);
    return times;
  }
  void RunFor(TimeNs duration) {
    for (TimeNs end = now_ + duration; now_ < end;) Cycle();
  }

  std::uint64_t estimates() { return joint_angles_->harness->Written("joint_angles"); }
  // Mean |estimated - true| over the DOF with an estimate (NaN: thumb_upper), in degrees.
  double EstimateErrorDeg() {
    const auto& estimated = joint_angles_->harness->Latest<msg::HandJointAngles>("joint_angles");
    const auto& truth = hand_->harness->Latest<msg::HandJointAngles>("joint_angles");
    double sum = 0;
    int count = 0;
    for (std::size_t dof = 0; dof < hand::kDofCount; ++dof) {
      if (std::isnan(estimated.rad()[dof])) continue;
      sum += std::abs(estimated.rad()[dof] - truth.rad()[dof]);
      ++count;
    }
    return count == 0 ? NAN : sum / count * 180.0 / M_PI;
  }

 private:
  struct Link {
    std::size_t consumer;
    std::string input;
    Copy copy;
  };
  struct Node {
    std::unique_ptr<ComponentHarness> harness;
    Stage stage = Stage::kNone;
    TimeNs period_ns = 0;  // 0: input-triggered
    bool has_new = false;
    // Per output port: the samples already delivered and where they go.
    std::map<std::string, std::pair<std::uint64_t, std::vector<Link>>> outputs;
  };

  void Add(const graph::ComponentSpec& spec, const KnownType& known) {
    Node& node = nodes_.emplace_back();
    node.harness = std::make_unique<ComponentHarness>(known.make(), spec.name);
    node.stage = known.stage;
    if (spec.rate_hz) node.period_ns = static_cast<TimeNs>(std::llround(1e9 / *spec.rate_hz));
    for (const graph::ParameterSetting& setting : spec.parameters) {
      Check(node.harness->Set(setting.name, setting.value), setting.where.ToString());
    }
  }

  // Every input bound to a topic that one of the nodes writes gets that writer's samples.
  void Connect(const graph::GraphSpec& graph) {
    std::map<std::string, std::pair<std::size_t, std::string>> writers;  // topic -> node, port
    std::map<std::string, std::size_t> index;
    for (std::size_t i = 0; i < nodes_.size(); ++i)
      index[nodes_[i].harness->component().name()] = i;
    for (const graph::ComponentSpec& spec : graph.components) {
      if (!index.contains(spec.name)) continue;
      for (const graph::PortBinding& binding : spec.bindings) {
        if (binding.direction == PortDirection::kOutput) {
          writers[binding.topic] = {index[spec.name], binding.port};
        }
      }
    }
    for (const graph::ComponentSpec& spec : graph.components) {
      if (!index.contains(spec.name)) continue;
      Node& consumer = nodes_[index[spec.name]];
      for (const graph::PortBinding& binding : spec.bindings) {
        const auto writer = writers.find(binding.topic);
        if (binding.direction != PortDirection::kInput || writer == writers.end()) continue;
        const PortBase* port = FindPort(consumer.harness->component(), binding.port);
        const Copy copy =
            port == nullptr
                ? nullptr
                : CopyFor<msg::ImuSample, msg::OrientationEstimate, msg::HandJointAngles,
                          msg::ChamberPressures, msg::Scalar>(port->schema().type);
        if (copy == nullptr) {
          Fail(binding.where.ToString() + ": input " + spec.name + "." + binding.port +
               " has a type the benchmark does not carry");
          continue;
        }
        nodes_[writer->second.first].outputs[writer->second.second].second.push_back(
            {index[spec.name], binding.port, copy});
      }
    }
  }

  void Tick(CycleTimes& times) {
    for (Node& node : nodes_) {
      const bool due = node.period_ns > 0 ? now_ % node.period_ns == 0 : node.has_new;
      if (!due) continue;
      node.has_new = false;
      node.harness->SetTime(now_);
      const auto start = std::chrono::steady_clock::now();
      node.harness->Step(now_);
      const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                          std::chrono::steady_clock::now() - start)
                          .count();
      if (node.stage == Stage::kMekf) times.mekf_ns += ns;
      if (node.stage == Stage::kJointAngles) times.joint_angles_ns += ns;
      if (node.stage == Stage::kControl) times.control_ns += ns;
      Deliver(node);
    }
  }

  void Deliver(Node& node) {
    for (auto& [output, delivery] : node.outputs) {
      auto& [delivered, links] = delivery;
      const std::uint64_t written = node.harness->Written(output);
      if (written == delivered) continue;
      delivered = written;
      for (const Link& link : links) {
        Node& consumer = nodes_[link.consumer];
        consumer.harness->SetTime(now_);
        link.copy(*node.harness, output, *consumer.harness, link.input);
        consumer.has_new = true;
      }
    }
  }

  void Check(const Status& status, const std::string& where) {
    if (!status.ok()) Fail(where + ": " + status.message());
  }
  void Fail(const std::string& message) {
    if (error_.empty()) error_ = message;
  }

  std::vector<Node> nodes_;
  Node* joint_angles_ = nullptr;
  Node* hand_ = nullptr;
  TimeNs now_ = 0;
  std::string error_;
};

double Median(LatencyRecorder& recorder) { return static_cast<double>(recorder.Summarize().p50); }

void BM_HandCycle(benchmark::State& state) {
  HandCycleRig rig;
  if (rig.error().empty()) rig.RunFor(kWarmUpNs);
  if (!rig.error().empty()) {
    state.SkipWithError(rig.error().c_str());
    return;
  }
  LatencyRecorder cycle, mekf, joint_angles, control;
  for (LatencyRecorder* recorder : {&cycle, &mekf, &joint_angles, &control}) {
    recorder->Reserve(static_cast<std::size_t>(state.max_iterations));
  }
  const std::uint64_t estimates_before = rig.estimates();
  for (auto _ : state) {
    const HandCycleRig::CycleTimes times = rig.Cycle();
    cycle.Add(times.total());
    mekf.Add(times.mekf_ns);
    joint_angles.Add(times.joint_angles_ns);
    control.Add(times.control_ns);
  }
  // One estimate per cycle: the filters stepped on every cycle's samples.
  const std::uint64_t estimates = rig.estimates() - estimates_before;
  const double error_deg = rig.EstimateErrorDeg();
  if (estimates != static_cast<std::uint64_t>(state.iterations()) ||
      !(error_deg < kMaxEstimateErrorDeg)) {
    const std::string message = std::to_string(estimates) + " estimates in " +
                                std::to_string(state.iterations()) + " cycles, error " +
                                std::to_string(error_deg) + " deg";
    state.SkipWithError(message.c_str());
    return;
  }
  const Summary summary = cycle.Summarize();
  const double median_ns = static_cast<double>(summary.p50);
  state.counters["median_ns"] = median_ns;
  state.counters["p99_ns"] = static_cast<double>(summary.p99);
  state.counters["mekf_ns"] = Median(mekf);
  state.counters["joint_angles_ns"] = Median(joint_angles);
  state.counters["control_ns"] = Median(control);
  state.counters["core_percent"] = 100.0 * kControlRateHz * median_ns * 1e-9;
  state.counters["estimate_error_deg"] = error_deg;
  state.SetItemsProcessed(state.iterations());
}
// 60 s of graph time per repetition.
BENCHMARK(BM_HandCycle)->Iterations(6000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace plexus::bench

BENCHMARK_MAIN();
