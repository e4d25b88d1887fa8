// File: common/serial/serial_link.h
//
// The link thread of a driver that talks to a board over a serial line: it opens the device
// (SerialPort) and, while it is away, tries again every reconnect_interval (logging once per
// distinct reason); reads non-blockingly and hands the bytes to the driver's protocol; closes
// on end of file, EIO, a hang-up or a failed poll, and marks the data stale then; counts what
// happens in LinkCounters and rate-limits fault lines (FaultLogLimiter). The driver keeps only
// its protocol: a Protocol's callbacks, all on the link thread, feed its receiver, handle its
// events, send what is due and say when they want to be called next.
//
// Example (in a driver component that implements serial::SerialLink::Protocol):
//   serial::SerialLink link_{log(), *this};                  // a member
//   link_.Start({.device = device_, .baud = baud_, ...});     // Activate()
//   link_.counters().CopyTo(health);                          // Step()
//   link_.Stop();                                             // Deactivate()
//   // In a callback: link_.Send(bytes, "request", now); link_.LogFault(now, "%s ...", ...);
#pragma once

#include <termios.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>
#include <thread>

#include "common/serial/link_health.h"
#include "common/serial/sequence_tracker.h"
#include "common/serial/serial_port.h"
#include "plexus/log.h"
#include "plexus/status.h"

namespace plexus::serial {

// A parameter in seconds as a duration of the link's clock (steady_clock), for its deadlines.
inline std::chrono::steady_clock::duration Seconds(double seconds) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(seconds));
}

// A time of the link's clock in nanoseconds, the host time base of a board clock's mapping.
inline std::int64_t Nanoseconds(std::chrono::steady_clock::time_point time) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(time.time_since_epoch()).count();
}

class SerialLink {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr Clock::time_point kNever = Clock::time_point::max();

  // The driver's side of the link; every call comes from the link thread.
  class Protocol {
   public:
    // The device opened: a new conversation, the receiver at offset 0.
    virtual void Connected(Clock::time_point now) = 0;
    // Bytes read from the device at `now`.
    virtual void Received(std::string_view bytes, Clock::time_point now) = 0;
    // The link is lost, the port still open: report what the receiver had in progress.
    virtual void Lost(Clock::time_point now) = 0;
    // Checks deadlines and sends what is due while connected; returns when to be called again
    // at the latest (bytes arriving call it sooner).
    virtual Clock::time_point Serve(Clock::time_point now) = 0;
    // The link thread stops with the port open: the last words to the board.
    virtual void Stopping(Clock::time_point now) = 0;

   protected:
    ~Protocol() = default;
  };

  struct Settings {
    std::string device;
    speed_t baud = B115200;
    std::string baud_name;            // as the graph wrote it, for messages
    double reconnect_interval = 0.5;  // s
    // Ends "connected to DEVICE at BAUD baud" ("; waiting up to 10 s for the board's banner").
    std::string connected_note;
    // What losing the board means, in "lost DEVICE (why): NOTE; trying again every 0.5 s".
    std::string lost_note;
  };

  SerialLink(const Logger& log, Protocol& protocol) : log_(log), protocol_(protocol) {}
  ~SerialLink() { Stop(); }
  SerialLink(const SerialLink&) = delete;
  SerialLink& operator=(const SerialLink&) = delete;

  // Resets the counters (disconnected, stale) and starts the link thread.
  Status Start(Settings settings);
  // Wakes the link thread, which calls Stopping() if connected, closes the port and ends.
  void Stop();

  // Step() reads them (relaxed loads); the protocol counts its own events in them.
  LinkCounters& counters() { return counters_; }
  const LinkCounters& counters() const { return counters_; }

  // ---- For the protocol, on the link thread. ----
  const std::string& device() const { return settings_.device; }
  bool is_open() const { return port_.is_open(); }
  bool stale() const { return counters_.stale.load(std::memory_order_relaxed); }
  // Sets health.stale; true when it changed (going stale counts a stale event).
  bool SetStale(bool stale);
  // Writes `bytes` (a `what`, for messages); counts a frame sent or a send failure.
  bool Send(std::string_view bytes, const char* what, Clock::time_point now);
  // Counts a receiver's fault and logs its message.
  template <typename StreamFault>
  void Fault(const StreamFault& fault, Clock::time_point now) {
    counters_.CountFault(fault);
    LogFault(now, "%s %s", device().c_str(), fault.message.c_str());
  }
  // Counts and logs what SequenceTracker says of frame `seq` at byte `offset` (a `noun`, as
  // "sample"); `restart` ends the line for a counter back at 0 ("the board restarted"). False
  // for a repeated frame, which is old data to drop.
  template <typename Counter>
  bool Sequence(const typename SequenceTracker<Counter>::Result& order, Counter seq,
                std::uint64_t offset, const char* noun, const char* restart, Clock::time_point now);
  // Logs a fault line (a warning) unless FaultLogLimiter's ten came this second already; the
  // count of those left out is logged when the second is over.
  void LogFault(Clock::time_point now, const char* format, ...)
      __attribute__((format(printf, 3, 4)));

 private:
  void Loop();
  // Waits up to `timeout` for Stop(); true when it came.
  bool WaitForStop(Clock::duration timeout);
  void Connect(Clock::time_point now);
  void Disconnect(const std::string& why, Clock::time_point now);
  // Reads what the device has; false when the link went away.
  bool Receive();
  void ReportSuppressedFaults(Clock::time_point now);

  const Logger& log_;
  Protocol& protocol_;
  Settings settings_;
  LinkCounters counters_;

  // The link thread's alone while it runs.
  SerialPort port_;
  Clock::time_point next_connect_{};  // so that a device failing as it opens is not busy-looped
  std::string last_open_error_;
  FaultLogLimiter fault_log_;

  int stop_fd_ = -1;  // an eventfd that wakes the link thread to stop
  std::thread thread_;
};

template <typename Counter>
bool SerialLink::Sequence(const typename SequenceTracker<Counter>::Result& order, Counter seq,
                          std::uint64_t offset, const char* noun, const char* restart,
                          Clock::time_point now) {
  using Verdict = typename SequenceTracker<Counter>::Verdict;
  const auto at = static_cast<unsigned long long>(offset);
  const auto value = static_cast<unsigned long long>(seq);
  const auto previous = static_cast<unsigned long long>(order.previous);
  const char* name = device().c_str();
  switch (order.verdict) {
    case Verdict::kFirst:
    case Verdict::kNext:
      return true;
    case Verdict::kSkipped:
      LinkCounters::Increment(counters_.sequence_gaps);
      LinkCounters::Increment(counters_.frames_missed, order.missed);
      LogFault(now, "%s byte %llu: %s %llu follows %s %llu (%llu missing)", name, at, noun, value,
               noun, previous, static_cast<unsigned long long>(order.missed));
      return true;
    case Verdict::kRestarted:
      LinkCounters::Increment(counters_.device_resets);
      LogFault(now, "%s byte %llu: %s 0 follows %s %llu%s", name, at, noun, noun, previous,
               restart);
      return true;
    case Verdict::kBackwards:
      LinkCounters::Increment(counters_.sequence_gaps);
      LogFault(now, "%s byte %llu: %s %llu follows %s %llu", name, at, noun, value, noun, previous);
      return true;
    case Verdict::kRepeated:
      LinkCounters::Increment(counters_.sequence_gaps);
      LogFault(now, "%s byte %llu: %s %llu repeated; ignored as old data", name, at, noun, value);
      return false;
  }
  return true;
}

}  // namespace plexus::serial
