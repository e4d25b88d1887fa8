// The executor: runs the components of one host, in data-dependency order within each tick, on
// one thread, against one of two clocks.
//
// Scheduling. A periodic component runs at its rate, first at the start time; an input-triggered
// component runs in every tick in which its trigger input received a sample (from a component
// earlier in the same tick, or from DDS). All components due at one instant run in one tick, in
// the order the graph check computed (writers before their feedthrough readers), so a multi-rate
// graph is deterministic.
//
// Clocks. kSimulated: lockstep, time jumps from tick to tick, nothing waits (unless a real-time
// factor paces it); the same graph and seed give bit-identical outputs. kWall: graph time is
// CLOCK_MONOTONIC shifted to the epoch at start (steady, and readable as a date); the thread
// sleeps until the next tick on an absolute deadline, wakes early for DDS input, counts overruns
// (activations skipped because a tick came more than one period late) and steps over their
// component's budget, and says both in the log at most once a second, naming who.
//
// Faults. A step that faults (component_instance.h) stops only that component, or, with
// FaultPolicy::kStop, ends the run after the current tick. Before each step the executor says in
// its StepRecord which component steps since when, for the watchdog and the supervisor.
#pragma once

#include <sys/types.h>

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "component_instance.h"
#include "runtime/cycle_clock.h"
#include "runtime/periodic_schedule.h"
#include "step_record.h"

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

// Work for the thread that runs ticks, at the start of each tick: between steps, never during
// one (the parameter service's changes). Must not allocate, lock or block.
class TickPrologue {
 public:
  virtual ~TickPrologue() = default;
  // `now_ns` is the tick's graph time, `run_start_ns` the run's.
  virtual void BeforeTick(TimeNs now_ns, TimeNs run_start_ns) = 0;
};

// What a component's fault does to the rest of the graph (<executor on_fault=...>).
enum class FaultPolicy {
  kContinue,  // the faulted component stops; the rest of the graph keeps running
  kStop,      // the whole run ends after the tick in which a component faulted
};

struct ExecutorOptions {
  ClockMode mode = ClockMode::kSimulated;
  TimeNs duration_ns = 0;  // 0: until RequestStop()
  int priority = 0;        // SCHED_FIFO priority when > 0 (kWall only)
  std::vector<int> cpus;   // CPU affinity of the executor thread; empty: unchanged
  FaultPolicy on_fault = FaultPolicy::kContinue;
  // kSimulated only: graph seconds per wall-clock second (10: ten times faster than real time);
  // 0: as fast as possible.
  double real_time_factor = 0.0;
  // Where the executor says what it steps; nullptr: a record of its own.
  StepRecord* step_record = nullptr;
  TickPrologue* prologue = nullptr;  // nullptr: none
};

struct ScheduledComponent {
  ComponentInstance* instance = nullptr;
  TimeNs period_ns = 0;          // nominal period (rounded); 0: input-triggered
  double rate_hz = 0.0;          // exact rate of a periodic component
  InputBase* trigger = nullptr;  // input-triggered only
  TimeNs budget_ns = 0;          // a step longer than this is over budget (kWall); 0: none
  std::vector<TopicBuffer*> exported_outputs;  // topics to hand to the transport after a step
};

struct ExecutorReport {
  TimeNs start_ns = 0;
  TimeNs end_ns = 0;
  std::uint64_t ticks = 0;
  std::uint64_t steps = 0;
  std::uint64_t overruns = 0;
  std::uint64_t over_budget = 0;  // steps longer than their component's budget
  bool faulted = false;           // some component faulted in a step
  // The first component that faulted in a step, or nullptr.
  const ComponentInstance* first_fault = nullptr;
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
  // The watchdog gave up on a step, which may be running on a DDS thread that holds the tick
  // token for good: stops Run() without waiting for the token (and without taking it again).
  void AbandonStuckTick();
  bool stop_requested() const { return stop_requested_.load(std::memory_order_relaxed); }
  StepRecord& step_record() const { return *record_; }
  const std::vector<ScheduledComponent>& schedule() const { return components_; }

  // For the transport, on the thread on which DDS samples arrived, after queueing them: when the
  // executor is idle in a wall-clock run, runs the ticks they trigger right here (so a reply needs
  // no thread wake-up, as with a raw Fast DDS listener) and returns true; returns false when the
  // executor thread is busy or the run is lockstep or real-time (SCHED_FIFO), and the transport
  // then wakes the executor thread instead. Ticks never run on two threads at once.
  bool RunReceivedTicks();

 private:
  void RunTick();
  // The earliest activation due of any periodic component (as RunTick() left them).
  TimeNs NextTickTime() const { return next_tick_ns_; }
  bool WaitUntil(TimeNs deadline_ns);  // false when woken for another reason
  TimeNs WallNow() const;
  void ApplyThreadSettings(ExecutorReport& report);
  // Counts a step over budget and says so, at most once a second per component.
  void NoteOverBudget(std::size_t component, std::uint64_t duration_ns, std::uint64_t now_ticks);
  // Says how many activations were skipped, at most once a second.
  void NoteOverruns(std::uint64_t missed, std::uint64_t now_ticks);
  void ReportPendingTimingProblems();

  std::vector<ScheduledComponent> components_;
  // When each periodic component's next activation is due (runtime/periodic_schedule.h).
  std::vector<TimeNs> next_due_;
  std::vector<PeriodicSchedule> schedules_;  // set by Run(), which knows the start
  // The earliest of next_due_ over the periodic components, kept by RunTick() as it moves them
  // (it visits every component anyway), so that a lockstep tick needs no second pass to find
  // the next one.
  TimeNs next_tick_ns_ = 0;
  std::vector<std::uint64_t> activations_;
  std::vector<TimeNs> previous_step_;  // -1: never stepped
  // Over-budget steps not yet reported, per component, and when the last report was.
  struct BudgetReport {
    std::uint64_t count = 0;
    std::uint64_t longest_ns = 0;
    std::uint64_t reported_ticks = 0;
    bool ever_reported = false;
  };
  std::vector<BudgetReport> budget_reports_;
  // Skipped activations not yet reported, and the longest step meanwhile.
  struct OverrunReport {
    std::uint64_t missed = 0;
    std::uint64_t reported_ticks = 0;
    bool ever_reported = false;
  } overrun_report_;
  std::uint64_t longest_step_ns_ = 0;  // since the last overrun report
  std::size_t longest_step_component_ = 0;
  ExecutorOptions options_;
  StepRecord own_record_;
  StepRecord* record_ = nullptr;
  TopicTransport* transport_;
  CycleClock cycle_clock_;
  TimeNs& now_ns_;
  // Samples from DDS wait for another tick. Like next_due_, only touched by the thread holding
  // the tick token (busy_).
  bool import_pending_ = false;
  TimeNs end_ns_ = 0;
  // Held by whichever thread runs ticks (the executor's, or a DDS thread in RunReceivedTicks());
  // acquiring it orders all of the executor's state between the two.
  std::atomic<bool> busy_{false};
  std::atomic<bool> accepting_received_ticks_{false};
  std::atomic<bool> tick_abandoned_{false};
  // False once AbandonStuckTick() was called: the token may never come back.
  [[nodiscard]] bool AcquireTicks();
  void ReleaseTicks() { busy_.store(false, std::memory_order_release); }
  TimeNs start_ns_ = 0;
  TimeNs monotonic_to_graph_ns_ = 0;
  TimeNs paced_wall_start_ns_ = 0;  // kSimulated with a real-time factor: wall time of start_ns_
  std::atomic<bool> stop_requested_{false};
  int stop_fd_ = -1;   // eventfd written by RequestStop()
  int timer_fd_ = -1;  // absolute-deadline timer (kWall)
  int epoll_fd_ = -1;
  ExecutorReport report_;
};

}  // namespace plexus::internal
