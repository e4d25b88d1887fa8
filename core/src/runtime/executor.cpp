#include "runtime/executor.h"

#include <pthread.h>
#include <sched.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/timerfd.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>

namespace plexus::internal {

namespace {
constexpr TimeNs kNever = std::numeric_limits<TimeNs>::max();

TimeNs ClockNs(clockid_t clock) {
  timespec ts;
  clock_gettime(clock, &ts);
  return static_cast<TimeNs>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec;
}
}  // namespace

Executor::Executor(std::vector<ScheduledComponent> components, ExecutorOptions options,
                   TopicTransport* transport, TimeNs* clock)
    : components_(std::move(components)),
      next_due_(components_.size(), 0),
      schedules_(components_.size()),
      activations_(components_.size(), 0),
      previous_step_(components_.size(), -1),
      budget_reports_(components_.size()),
      options_(std::move(options)),
      transport_(transport),
      now_ns_(*clock) {
  record_ = options_.step_record != nullptr ? options_.step_record : &own_record_;
  for (ScheduledComponent& scheduled : components_) scheduled.instance->WatchSteps(record_);
  stop_fd_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (options_.mode == ClockMode::kWall) {
    const TimeNs monotonic = ClockNs(CLOCK_MONOTONIC);
    monotonic_to_graph_ns_ = ClockNs(CLOCK_REALTIME) - monotonic;
    start_ns_ = monotonic + monotonic_to_graph_ns_;
  }
  // A paced lockstep run sleeps between ticks too, on the same timer.
  if (options_.mode == ClockMode::kWall || options_.real_time_factor > 0) {
    timer_fd_ = timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
    epoll_fd_ = epoll_create1(EPOLL_CLOEXEC);
    for (int fd : {timer_fd_, stop_fd_, transport_ != nullptr ? transport_->wake_fd() : -1}) {
      if (fd < 0) continue;
      epoll_event event{};
      event.events = EPOLLIN;
      event.data.fd = fd;
      epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, fd, &event);
    }
  }
  now_ns_ = start_ns_;
}

Executor::~Executor() {
  for (int fd : {stop_fd_, timer_fd_, epoll_fd_}) {
    if (fd >= 0) close(fd);
  }
}

void Executor::RequestStop() {
  stop_requested_.store(true);
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t written = write(stop_fd_, &one, sizeof one);
}

void Executor::AbandonStuckTick() {
  tick_abandoned_.store(true, std::memory_order_release);
  RequestStop();
}

TimeNs Executor::WallNow() const { return ClockNs(CLOCK_MONOTONIC) + monotonic_to_graph_ns_; }

namespace {

// The calling thread's CPU affinity and scheduling, put back when the run ends: the thread that
// ran one graph (plexus test runs many, and forks helpers) must not keep another's SCHED_FIFO.
class ThreadSettingsRestorer {
 public:
  ThreadSettingsRestorer() {
    saved_affinity_ = pthread_getaffinity_np(pthread_self(), sizeof affinity_, &affinity_) == 0;
    saved_scheduling_ = pthread_getschedparam(pthread_self(), &policy_, &parameters_) == 0;
  }
  ~ThreadSettingsRestorer() {
    if (saved_scheduling_) pthread_setschedparam(pthread_self(), policy_, &parameters_);
    if (saved_affinity_) pthread_setaffinity_np(pthread_self(), sizeof affinity_, &affinity_);
  }
  ThreadSettingsRestorer(const ThreadSettingsRestorer&) = delete;
  ThreadSettingsRestorer& operator=(const ThreadSettingsRestorer&) = delete;

 private:
  cpu_set_t affinity_{};
  int policy_ = SCHED_OTHER;
  sched_param parameters_{};
  bool saved_affinity_ = false;
  bool saved_scheduling_ = false;
};

}  // namespace

void Executor::ApplyThreadSettings(ExecutorReport& report) {
  if (options_.mode != ClockMode::kWall) return;
  if (!options_.cpus.empty()) {
    cpu_set_t set;
    CPU_ZERO(&set);
    for (int cpu : options_.cpus) CPU_SET(cpu, &set);
    if (const int error = pthread_setaffinity_np(pthread_self(), sizeof set, &set)) {
      report.warnings.push_back(std::string("CPU affinity not applied: ") + std::strerror(error));
    }
  }
  if (options_.priority > 0) {
    sched_param parameters{};
    parameters.sched_priority = options_.priority;
    if (const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &parameters)) {
      report.warnings.push_back("SCHED_FIFO priority " + std::to_string(options_.priority) +
                                " not applied (" + std::strerror(error) +
                                "); running with normal scheduling");
    }
  }
  // Said now, as the run starts, not when it ends.
  const Logger logger("executor");
  for (const std::string& warning : report.warnings) logger.Warn("%s", warning.c_str());
}

bool Executor::WaitUntil(TimeNs deadline_ns) {
  itimerspec timer{};
  const TimeNs monotonic_deadline = deadline_ns - monotonic_to_graph_ns_;
  timer.it_value.tv_sec = monotonic_deadline / kNsPerSecond;
  timer.it_value.tv_nsec = monotonic_deadline % kNsPerSecond;
  timerfd_settime(timer_fd_, TFD_TIMER_ABSTIME, &timer, nullptr);
  bool timer_expired = false;
  epoll_event events[4];
  for (;;) {
    const int count = epoll_wait(epoll_fd_, events, 4, -1);
    if (count < 0) return false;  // EINTR: a signal; the caller looks at why
    bool other = false;
    for (int i = 0; i < count; ++i) {
      std::uint64_t value = 0;
      if (events[i].data.fd == timer_fd_) {
        timer_expired = read(timer_fd_, &value, sizeof value) > 0 || timer_expired;
      } else if (events[i].data.fd == stop_fd_) {
        other = true;
      } else {
        [[maybe_unused]] const ssize_t drained = read(events[i].data.fd, &value, sizeof value);
        other = true;
      }
    }
    if (timer_expired) return true;
    if (other) return false;
  }
}

ExecutorReport Executor::Run() {
  report_ = ExecutorReport{};
  const ThreadSettingsRestorer restore_thread_settings;
  ApplyThreadSettings(report_);
  // On the wall clock the schedule starts now, not when the executor was made: configuring the
  // components in between (opening devices, DDS discovery) must not count as overruns.
  if (options_.mode == ClockMode::kWall) start_ns_ = WallNow();
  now_ns_ = start_ns_;
  report_.start_ns = start_ns_;
  record_->run_start_ns.store(start_ns_, std::memory_order_relaxed);
  record_->graph_time_ns.store(start_ns_, std::memory_order_relaxed);
  next_tick_ns_ = kNever;
  for (std::size_t i = 0; i < components_.size(); ++i) {
    activations_[i] = 0;
    next_due_[i] = start_ns_;
    schedules_[i] = {.start_ns = start_ns_,
                     .rate_hz = components_[i].rate_hz,
                     .period_ns = components_[i].period_ns};
    if (components_[i].period_ns > 0) next_tick_ns_ = start_ns_;
    budget_reports_[i] = BudgetReport{};
    components_[i].instance->SetRunStart(start_ns_);
  }
  overrun_report_ = OverrunReport{};
  longest_step_ns_ = 0;
  const TimeNs end_ns = options_.duration_ns > 0 ? start_ns_ + options_.duration_ns : kNever;
  end_ns_ = end_ns;
  const bool paced = options_.mode == ClockMode::kSimulated && options_.real_time_factor > 0;
  if (paced) paced_wall_start_ns_ = ClockNs(CLOCK_MONOTONIC) + monotonic_to_graph_ns_;
  // A real-time executor keeps every tick on its own SCHED_FIFO thread.
  const bool received_ticks =
      options_.mode == ClockMode::kWall && options_.priority <= 0 && transport_ != nullptr;
  if (received_ticks) transport_->AttachExecutor(this);
  accepting_received_ticks_.store(received_ticks, std::memory_order_release);

  while (!stop_requested_.load(std::memory_order_relaxed)) {
    if (options_.mode == ClockMode::kSimulated) {
      // Lockstep: DDS input, if any, is taken at tick boundaries only.
      const TimeNs next_tick = NextTickTime();
      if (next_tick >= end_ns) break;
      if (paced) {
        const auto graph_elapsed = static_cast<double>(next_tick - start_ns_);
        const TimeNs wall_due =
            paced_wall_start_ns_ + static_cast<TimeNs>(graph_elapsed / options_.real_time_factor);
        if (ClockNs(CLOCK_MONOTONIC) + monotonic_to_graph_ns_ < wall_due && !WaitUntil(wall_due)) {
          continue;  // woken for a stop request (or DDS input, taken at the tick)
        }
      }
      now_ns_ = next_tick;
      if (transport_ != nullptr) {
        // Each queued sample gets a tick of its own, at this same instant.
        while (transport_->Import()) RunTick();
      }
      RunTick();
      continue;
    }
    // The schedule and the pending imports belong to whichever thread holds the token.
    if (!AcquireTicks()) break;
    const TimeNs deadline = std::min(NextTickTime(), end_ns);
    const bool import_pending = import_pending_;
    ReleaseTicks();
    if (import_pending) {
      // Samples from DDS still queued: give the next one its tick now.
    } else if (deadline == kNever) {
      // Only input-triggered components: sleep until input or stop.
      WaitUntil(kNever / 2);
    } else if (WallNow() < deadline) {
      WaitUntil(deadline);
    }
    if (!AcquireTicks()) break;
    now_ns_ = WallNow();
    if (now_ns_ >= end_ns) {
      ReleaseTicks();
      break;
    }
    import_pending_ = transport_ != nullptr && transport_->Import();
    RunTick();
    ReleaseTicks();
  }
  if (received_ticks) {
    // No DDS thread may start a tick from here on (nor can one whose step is stuck holding the
    // token: RunReceivedTicks() checks for a stop request under it).
    const bool token = AcquireTicks();
    accepting_received_ticks_.store(false, std::memory_order_release);
    if (token) ReleaseTicks();
    transport_->AttachExecutor(nullptr);
  }
  ReportPendingTimingProblems();
  // A bounded lockstep run has covered its whole duration even though its last tick came earlier.
  report_.end_ns = options_.mode == ClockMode::kWall      ? WallNow()
                   : end_ns != kNever && !stop_requested_ ? end_ns
                                                          : now_ns_;
  return report_;
}

bool Executor::AcquireTicks() {
  bool expected = false;
  while (!busy_.compare_exchange_weak(expected, true, std::memory_order_acquire)) {
    expected = false;
    // Held by a DDS thread for the few microseconds of a triggered tick, or for good by one whose
    // step the watchdog gave up on.
    if (tick_abandoned_.load(std::memory_order_acquire)) return false;
    sched_yield();
  }
  return true;
}

bool Executor::RunReceivedTicks() {
  if (!accepting_received_ticks_.load(std::memory_order_acquire)) return false;
  bool expected = false;
  if (!busy_.compare_exchange_strong(expected, true, std::memory_order_acquire)) return false;
  // Checked again under the token: the run may have ended meanwhile.
  if (!accepting_received_ticks_.load(std::memory_order_relaxed) ||
      stop_requested_.load(std::memory_order_relaxed)) {
    ReleaseTicks();
    return false;
  }
  bool pending = true;
  while (pending) {
    now_ns_ = WallNow();
    if (now_ns_ >= end_ns_) break;
    pending = transport_->Import();
    RunTick();
  }
  import_pending_ = false;
  ReleaseTicks();
  return true;
}

void Executor::NoteOverBudget(std::size_t component, std::uint64_t duration_ns,
                              std::uint64_t now_ticks) {
  ScheduledComponent& scheduled = components_[component];
  auto& counter = scheduled.instance->statistics().over_budget;
  counter.store(counter.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  ++report_.over_budget;
  BudgetReport& pending = budget_reports_[component];
  ++pending.count;
  pending.longest_ns = std::max(pending.longest_ns, duration_ns);
  if (pending.ever_reported &&
      cycle_clock_.TicksToNs(now_ticks - pending.reported_ticks) < kNsPerSecond) {
    return;
  }
  const Logger logger("executor");
  logger.Warn("component \"%s\" (%s): %llu step%s over its %.3f ms budget%s, the longest %.3f ms",
              scheduled.instance->name().c_str(), scheduled.instance->type_name().c_str(),
              static_cast<unsigned long long>(pending.count), pending.count == 1 ? "" : "s",
              static_cast<double>(scheduled.budget_ns) / 1e6,
              pending.ever_reported ? " in the last second" : "",
              static_cast<double>(pending.longest_ns) / 1e6);
  pending = BudgetReport{.reported_ticks = now_ticks, .ever_reported = true};
}

void Executor::NoteOverruns(std::uint64_t missed, std::uint64_t now_ticks) {
  overrun_report_.missed += missed;
  if (overrun_report_.ever_reported &&
      cycle_clock_.TicksToNs(now_ticks - overrun_report_.reported_ticks) < kNsPerSecond) {
    return;
  }
  const ComponentInstance& slowest = *components_[longest_step_component_].instance;
  const Logger logger("executor");
  logger.Warn(
      "the executor fell behind: %llu activation%s skipped%s; the longest step meanwhile "
      "was component \"%s\" (%s), %.3f ms",
      static_cast<unsigned long long>(overrun_report_.missed),
      overrun_report_.missed == 1 ? "" : "s",
      overrun_report_.ever_reported ? " in the last second" : "", slowest.name().c_str(),
      slowest.type_name().c_str(), static_cast<double>(longest_step_ns_) / 1e6);
  overrun_report_ = OverrunReport{.reported_ticks = now_ticks, .ever_reported = true};
  longest_step_ns_ = 0;
}

void Executor::ReportPendingTimingProblems() {
  const Logger logger("executor");
  for (std::size_t i = 0; i < components_.size(); ++i) {
    const BudgetReport& pending = budget_reports_[i];
    if (pending.count == 0) continue;
    logger.Warn(
        "component \"%s\" (%s): %llu more step%s over its %.3f ms budget, the longest "
        "%.3f ms",
        components_[i].instance->name().c_str(), components_[i].instance->type_name().c_str(),
        static_cast<unsigned long long>(pending.count), pending.count == 1 ? "" : "s",
        static_cast<double>(components_[i].budget_ns) / 1e6,
        static_cast<double>(pending.longest_ns) / 1e6);
  }
  if (overrun_report_.missed > 0) {
    logger.Warn("the executor fell behind: %llu more activation%s skipped",
                static_cast<unsigned long long>(overrun_report_.missed),
                overrun_report_.missed == 1 ? "" : "s");
  }
}

void Executor::RunTick() {
  ++report_.ticks;
  if (options_.prologue != nullptr) options_.prologue->BeforeTick(now_ns_, start_ns_);
  const bool timed = options_.mode == ClockMode::kWall;
  // Held in registers across the steps: only Run() moves the clock, and the schedule does not
  // change during a tick.
  const TimeNs now = now_ns_;
  const std::size_t count = components_.size();
  TimeNs next_tick = kNever;
  std::uint64_t last_ticks = cycle_clock_.Now();
  for (std::size_t i = 0; i < count; ++i) {
    ScheduledComponent& scheduled = components_[i];
    const bool periodic = scheduled.period_ns > 0;
    const bool due = periodic ? next_due_[i] <= now
                              : scheduled.trigger != nullptr && scheduled.trigger->HasNew();
    if (!due) {
      if (periodic) next_tick = std::min(next_tick, next_due_[i]);
      continue;
    }
    ComponentInstance& instance = *scheduled.instance;
    const bool steps = instance.state() == LifecycleState::kActive && !instance.UpdateHold(now);
    if (steps) {
      const TimeNs dt =
          previous_step_[i] < 0 ? (periodic ? scheduled.period_ns : 0) : now - previous_step_[i];
      const StepContext context{.now_ns = now,
                                .dt_ns = dt,
                                .period_ns = scheduled.period_ns,
                                .step_index = instance.steps_since_activation()};
      record_->graph_time_ns.store(now, std::memory_order_relaxed);
      record_->stepping.store(StepRecord::Pack(last_ticks, i), std::memory_order_release);
      const StepResult result = instance.Step(context);  // it ends the record's step
      const std::uint64_t ticks = cycle_clock_.Now();
      const std::uint64_t duration_ns = cycle_clock_.TicksToNs(ticks - last_ticks);
      instance.RecordStepDuration(duration_ns);
      if (timed) {
        if (duration_ns > longest_step_ns_) {
          longest_step_ns_ = duration_ns;
          longest_step_component_ = i;
        }
        if (scheduled.budget_ns > 0 &&
            duration_ns > static_cast<std::uint64_t>(scheduled.budget_ns)) {
          NoteOverBudget(i, duration_ns, ticks);
        }
      }
      last_ticks = ticks;
      previous_step_[i] = now;
      ++report_.steps;
      if (result == StepResult::kError) {
        report_.faulted = true;
        if (report_.first_fault == nullptr) report_.first_fault = &instance;
        if (options_.on_fault == FaultPolicy::kStop) RequestStop();  // the tick still completes
      }
      if (result == StepResult::kFinished && report_.finished_by == nullptr) {
        report_.finished_by = &instance;
        RequestStop();  // the rest of this tick still runs
      }
    }
    // A held or faulted component's safe values, written as it changed state, go out too.
    for (TopicBuffer* topic : scheduled.exported_outputs) transport_->Export(*topic);
    if (!periodic) continue;
    const PeriodicSchedule& schedule = schedules_[i];
    next_due_[i] = schedule.DueTime(++activations_[i]);
    if (next_due_[i] <= now) {
      // More than one period late: skip the missed activations rather than run a burst.
      const std::uint64_t next = schedule.FirstActivationAfter(now);
      const std::uint64_t missed = next - activations_[i];
      activations_[i] = next;
      next_due_[i] = schedule.DueTime(next);
      auto& overruns = instance.statistics().overruns;
      overruns.store(overruns.load(std::memory_order_relaxed) + missed, std::memory_order_relaxed);
      report_.overruns += missed;
      if (timed) NoteOverruns(missed, last_ticks);
    }
    next_tick = std::min(next_tick, next_due_[i]);
  }
  next_tick_ns_ = next_tick;
}

}  // namespace plexus::internal
