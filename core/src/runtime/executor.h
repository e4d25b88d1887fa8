// The executor: runs the components of one host, in data-dependency order within each tick, on
// one thread, against one of two clocks.
//
// Scheduling. A periodic component runs at its rate, first at the start time; an input-triggered
// component runs in every tick in which its trigger input received a sample (from a component
// earlier in the same tick, or from DDS). All components due at one instant run in one tick, in
// the order the graph check computed (writers before their feedthrough readers), so a multi-rate
// graph is deterministic.
//
// Clocks. kSimulated: lockstep, time jumps from tick to tick, nothing waits; the same graph and
// seed give bit-identical outputs. kWall: graph time is CLOCK_MONOTONIC shifted to the epoch at
// start (steady, and readable as a date); the thread sleeps until the next tick on an absolute
// deadline, wakes early for DDS input, and counts overruns (activations skipped because a tick
// came more than one period late).
#pragma once

#include <sys/types.h>

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "component_instance.h"
#include "runtime/cycle_clock.h"

namespace plexus::internal {

enum class ClockMode { kWall, kSimulated };

// The host's DDS bridge as the executor sees it: samples in before a tick, samples out after the
// step that wrote them. Both run on the executor thread.
class Executor;

class TopicTransport {
 public:
  virtual ~TopicTransport() = default;
  // The executor that imports from this transport; the transport may call
  // Executor::RunReceivedTicks() from the thread that received samples. nullptr: detach.
  virtual void AttachExecutor(Executor* executor) = 0;
  // Moves at most one received sample per topic into its topic, so that an input-triggered
  // reader steps once per sample, each in a tick of its own; true if more samples wait (the
  // executor then runs another tick at once).
  virtual bool Import() = 0;
  // Publishes the samples written to `topic` since the previous call.
  virtual void Export(TopicBuffer& topic) = 0;
  // File descriptor that becomes readable when DDS samples wait to be imported; -1: none.
  virtual int wake_fd() const = 0;
};

struct ExecutorOptions {
  ClockMode mode = ClockMode::kSimulated;
  TimeNs duration_ns = 0;  // 0: until RequestStop()
  int priority = 0;        // SCHED_FIFO priority when > 0 (kWall only)
  std::vector<int> cpus;   // CPU affinity of the executor thread; empty: unchanged
};

struct ScheduledComponent {
  ComponentInstance* instance = nullptr;
  TimeNs period_ns = 0;            // nominal period (rounded); 0: input-triggered
  double rate_hz = 0.0;            // exact rate of a periodic component
  InputBase* trigger = nullptr;    // input-triggered only
  std::vector<TopicBuffer*> exported_outputs;  // topics to hand to the transport after a step
};

struct ExecutorReport {
  TimeNs start_ns = 0;
  TimeNs end_ns = 0;
  std::uint64_t ticks = 0;
  std::uint64_t steps = 0;
  std::uint64_t overruns = 0;
  bool faulted = false;  // some component returned kError
  // The component whose StepResult::kFinished ended the run, or nullptr.
  const ComponentInstance* finished_by = nullptr;
  std::vector<std::string> warnings;  // e.g. SCHED_FIFO refused; also logged when they happen
};

class Executor {
 public:
  // `clock` is the graph time that topics stamp samples with; the executor owns its value.
  Executor(std::vector<ScheduledComponent> components, ExecutorOptions options,
           TopicTransport* transport, TimeNs* clock);
  ~Executor();
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;


  // Runs ticks until the duration elapsed or a stop was requested. Components must be active.
  ExecutorReport Run();
  // Async-signal-safe: ends Run() after the current tick.
  void RequestStop();

  // For the transport, on the thread on which DDS samples arrived, after queueing them: when the
  // executor is idle in a wall-clock run, runs the ticks they trigger right here (so a reply needs
  // no thread wake-up, as with a raw Fast DDS listener) and returns true; returns false when the
  // executor thread is busy or the run is lockstep or real-time (SCHED_FIFO), and the transport
  // then wakes the executor thread instead. Ticks never run on two threads at once.
  bool RunReceivedTicks();

 private:
  void RunTick();
  TimeNs DueTime(std::size_t component, std::uint64_t activation) const;
  bool WaitUntil(TimeNs deadline_ns);  // kWall; false when woken for another reason
  TimeNs WallNow() const;
  void ApplyThreadSettings(ExecutorReport& report);

  std::vector<ScheduledComponent> components_;
  // Activation k of a periodic component is due at start + round(k * 1e9 / rate): computed from
  // k, not accumulated, so a rate whose period is no whole number of nanoseconds (30 Hz) does not
  // drift.
  std::vector<TimeNs> next_due_;
  std::vector<std::uint64_t> activations_;
  std::vector<TimeNs> previous_step_;  // -1: never stepped
  ExecutorOptions options_;
  TopicTransport* transport_;
  CycleClock cycle_clock_;
  TimeNs& now_ns_;
  bool import_pending_ = false;  // samples from DDS wait for another tick
  TimeNs end_ns_ = 0;
  // Held by whichever thread runs ticks (the executor's, or a DDS thread in RunReceivedTicks());
  // acquiring it orders all of the executor's state between the two.
  std::atomic<bool> busy_{false};
  std::atomic<bool> accepting_received_ticks_{false};
  void AcquireTicks();
  void ReleaseTicks() { busy_.store(false, std::memory_order_release); }
  TimeNs start_ns_ = 0;
  TimeNs monotonic_to_graph_ns_ = 0;
  std::atomic<bool> stop_requested_{false};
  int stop_fd_ = -1;   // eventfd written by RequestStop()
  int timer_fd_ = -1;  // absolute-deadline timer (kWall)
  int epoll_fd_ = -1;
  ExecutorReport report_;
};

}  // namespace plexus::internal
