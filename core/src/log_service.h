// The process' log queue and the thread that empties it (plexus/log.h explains the contract).
#pragma once

#include <cstdint>
#include <functional>

#include "plexus/log.h"

namespace plexus::internal {

struct LogLine {
  LogLevel level = LogLevel::kInfo;
  std::int64_t wall_time_ns = 0;  // CLOCK_REALTIME, for people reading logs of a robot
  char source[64] = {};
  char text[512] = {};
};

// The newest line of level warn or above that a thread logged while the host ran one of a
// component's calls: the component's own reason, for the host's fault report.
struct LogCapture {
  char text[256] = {};
  bool captured = false;
};

class LogService {
 public:
  // Lines below this level are discarded at the call site; default kInfo, or PLEXUS_LOG_LEVEL.
  static void SetMinimumLevel(LogLevel level);
  static LogLevel MinimumLevel();
  // Starts the thread that writes queued lines to stderr and to the sink. Until then (and after
  // Stop()) lines wait in the queue until Flush().
  static void Start();
  // Writes out everything queued, then stops the thread.
  static void Stop();
  // Writes out everything queued now, on the calling thread.
  static void Flush();
  // Also hands every line to `sink` (the host publishes them on the log topic); empty: none.
  static void SetSink(std::function<void(const LogLine&)> sink);

  // Queues one line; real-time safe (no allocation, no lock, no system call but the clock).
  static void Enqueue(LogLevel level, const char* source, const char* format, va_list args);
  // The queue in shared memory (MAP_SHARED) of `SharedQueueBytes()` bytes at `memory`, made
  // there by this call, so that after this process dies another can write out what it had
  // queued but not yet written: a crashed component's last words (cli/supervisor.h). Lines
  // queued before go out first.
  static std::size_t SharedQueueBytes();
  static void UseSharedQueue(void* memory);
  // In the other process, after the one that used the queue at `memory` has died: writes out
  // what is left in it, as the log thread would have.
  static void DrainSharedQueue(void* memory);
  // Lines of level warn or above logged on the calling thread are also copied to `capture`,
  // whatever the minimum level; nullptr stops. Real-time safe.
  static void CaptureOnThisThread(LogCapture* capture);
};

}  // namespace plexus::internal
