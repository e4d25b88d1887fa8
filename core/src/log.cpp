#include "plexus/log.h"

#include <time.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <new>
#include <string>
#include <thread>

#include "log_service.h"

namespace plexus {

const char* LogLevelName(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug:
      return "DEBUG";
    case LogLevel::kInfo:
      return "INFO";
    case LogLevel::kWarn:
      return "WARN";
    case LogLevel::kError:
      return "ERROR";
  }
  return "?";
}

#define PLEXUS_LOG_FORWARD(level) \
  va_list args;                   \
  va_start(args, format);         \
  Log(level, format, args);       \
  va_end(args)

void Logger::Debug(const char* format, ...) const { PLEXUS_LOG_FORWARD(LogLevel::kDebug); }
void Logger::Info(const char* format, ...) const { PLEXUS_LOG_FORWARD(LogLevel::kInfo); }
void Logger::Warn(const char* format, ...) const { PLEXUS_LOG_FORWARD(LogLevel::kWarn); }
void Logger::Error(const char* format, ...) const { PLEXUS_LOG_FORWARD(LogLevel::kError); }
#undef PLEXUS_LOG_FORWARD

void Logger::Log(LogLevel level, const char* format, va_list args) const {
  internal::LogService::Enqueue(level, source_.c_str(), format, args);
}

namespace internal {
namespace {

// A bounded multi-producer queue (Vyukov's): each slot carries a sequence number that says whose
// turn it is, so producers on any thread claim slots with one compare-and-swap and never wait.
class LogQueue {
 public:
  static constexpr std::size_t kCapacity = 1024;  // power of two

  LogQueue() {
    for (std::size_t i = 0; i < kCapacity; ++i) slots_[i].sequence.store(i);
  }

  // Returns the slot to fill, or nullptr when full; Publish() it when filled.
  LogLine* Claim(std::size_t& ticket) {
    std::size_t position = enqueue_.load(std::memory_order_relaxed);
    for (;;) {
      Slot& slot = slots_[position & (kCapacity - 1)];
      const std::size_t sequence = slot.sequence.load(std::memory_order_acquire);
      const auto difference = static_cast<std::ptrdiff_t>(sequence - position);
      if (difference == 0) {
        if (enqueue_.compare_exchange_weak(position, position + 1, std::memory_order_relaxed)) {
          ticket = position;
          return &slot.line;
        }
      } else if (difference < 0) {
        return nullptr;
      } else {
        position = enqueue_.load(std::memory_order_relaxed);
      }
    }
  }
  void Publish(std::size_t ticket) {
    slots_[ticket & (kCapacity - 1)].sequence.store(ticket + 1, std::memory_order_release);
  }

  // Single consumer (guarded by the service's drain mutex): the oldest published line, or
  // nullptr; it stays queued until Release(), so that a process killed while writing it out
  // leaves it for the supervisor (a line twice rather than none).
  const LogLine* Front() const {
    const Slot& slot = slots_[dequeue_ & (kCapacity - 1)];
    if (slot.sequence.load(std::memory_order_acquire) != dequeue_ + 1) return nullptr;
    return &slot.line;
  }
  void Release() {
    slots_[dequeue_ & (kCapacity - 1)].sequence.store(dequeue_ + kCapacity,
                                                      std::memory_order_release);
    ++dequeue_;
  }

 private:
  struct Slot {
    std::atomic<std::size_t> sequence;
    LogLine line;
  };
  std::array<Slot, kCapacity> slots_;
  alignas(64) std::atomic<std::size_t> enqueue_{0};
  alignas(64) std::size_t dequeue_ = 0;
};

LogLevel LevelFromEnvironment() {
  const char* value = std::getenv("PLEXUS_LOG_LEVEL");
  if (value == nullptr) return LogLevel::kInfo;
  const std::string level(value);
  if (level == "debug") return LogLevel::kDebug;
  if (level == "warn") return LogLevel::kWarn;
  if (level == "error") return LogLevel::kError;
  return LogLevel::kInfo;
}

struct State {
  LogQueue own_queue;
  // The queue in use: own_queue, or one in memory shared with a supervisor process, which
  // writes out what a crashed process had queued but not yet written.
  LogQueue* queue = &own_queue;
  std::atomic<LogLevel> minimum{LevelFromEnvironment()};
  std::atomic<std::uint64_t> dropped{0};
  std::uint64_t dropped_reported = 0;
  std::mutex drain_mutex;  // one drainer at a time; never taken by producers
  std::function<void(const LogLine&)> sink;
  std::mutex wake_mutex;
  std::condition_variable wake;
  std::atomic<bool> running{false};
  std::thread thread;
};

State& GetState() {
  static State* state = new State();  // never destroyed: logging works during static teardown
  return *state;
}

void WriteOut(State& state, const LogLine& line) {
  char buffer[sizeof(LogLine::source) + sizeof(LogLine::text) + 32];
  const int length = std::snprintf(buffer, sizeof buffer, "[%s] [%s] %s\n",
                                   LogLevelName(line.level), line.source, line.text);
  if (length > 0) {
    const std::size_t size = std::min(static_cast<std::size_t>(length), sizeof buffer - 1);
    [[maybe_unused]] const ssize_t written = ::write(STDERR_FILENO, buffer, size);
  }
  if (state.sink) state.sink(line);
}

void Drain(State& state) {
  std::lock_guard lock(state.drain_mutex);
  while (const LogLine* line = state.queue->Front()) {
    WriteOut(state, *line);
    state.queue->Release();
  }
  const std::uint64_t dropped = state.dropped.load();
  if (dropped != state.dropped_reported) {
    LogLine note;
    note.level = LogLevel::kWarn;
    std::snprintf(note.source, sizeof note.source, "plexus");
    std::snprintf(note.text, sizeof note.text, "log queue full: %llu lines dropped",
                  static_cast<unsigned long long>(dropped - state.dropped_reported));
    state.dropped_reported = dropped;
    WriteOut(state, note);
  }
}

}  // namespace

void LogService::SetMinimumLevel(LogLevel level) { GetState().minimum = level; }
LogLevel LogService::MinimumLevel() { return GetState().minimum; }

void LogService::SetSink(std::function<void(const LogLine&)> sink) {
  State& state = GetState();
  std::lock_guard lock(state.drain_mutex);
  state.sink = std::move(sink);
}

namespace {
// Set and cleared around every component call (twice a step): the initial-exec model reads it
// at a fixed offset from the thread pointer instead of through __tls_get_addr. libplexus is
// always a load-time dependency (of the host, the tests and the plugins it loads).
[[gnu::tls_model("initial-exec")]] thread_local LogCapture* thread_capture = nullptr;
}  // namespace

void LogService::CaptureOnThisThread(LogCapture* capture) { thread_capture = capture; }

void LogService::Enqueue(LogLevel level, const char* source, const char* format, va_list args) {
  if (level >= LogLevel::kWarn && thread_capture != nullptr) {
    va_list copy;
    va_copy(copy, args);
    std::vsnprintf(thread_capture->text, sizeof thread_capture->text, format, copy);
    va_end(copy);
    thread_capture->captured = true;
  }
  State& state = GetState();
  if (level < state.minimum.load(std::memory_order_relaxed)) return;
  std::size_t ticket = 0;
  LogLine* line = state.queue->Claim(ticket);
  if (line == nullptr) {
    state.dropped.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  line->level = level;
  timespec now;
  clock_gettime(CLOCK_REALTIME, &now);
  line->wall_time_ns = static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
  std::strncpy(line->source, source, sizeof line->source - 1);
  line->source[sizeof line->source - 1] = '\0';
  std::vsnprintf(line->text, sizeof line->text, format, args);
  state.queue->Publish(ticket);
  // No notify here (a futex wake is a system call); the log thread polls every few milliseconds.
}

void LogService::Flush() { Drain(GetState()); }

std::size_t LogService::SharedQueueBytes() { return sizeof(LogQueue); }

void LogService::UseSharedQueue(void* memory) {
  State& state = GetState();
  Drain(state);  // what was queued so far goes out first, in order
  std::lock_guard lock(state.drain_mutex);
  state.queue = new (memory) LogQueue();
}

void LogService::DrainSharedQueue(void* memory) {
  State& state = GetState();
  LogQueue& queue = *static_cast<LogQueue*>(memory);
  std::lock_guard lock(state.drain_mutex);
  while (const LogLine* line = queue.Front()) {
    WriteOut(state, *line);
    queue.Release();
  }
}

void LogService::Start() {
  State& state = GetState();
  if (state.running.exchange(true)) return;
  state.thread = std::thread([&state] {
    std::unique_lock lock(state.wake_mutex);
    while (state.running) {
      lock.unlock();
      Drain(state);
      lock.lock();
      state.wake.wait_for(lock, std::chrono::milliseconds(5));
    }
  });
}

void LogService::Stop() {
  State& state = GetState();
  if (state.running.exchange(false)) {
    state.wake.notify_all();
    state.thread.join();
  }
  Drain(state);
}

}  // namespace internal
}  // namespace plexus
