// File: hand/sensor_hub/udp_link.h
//
// The link thread of a driver that talks to a device in UDP datagrams, as serial::SerialLink is
// for a serial line: it binds a local address at Start() (so that a port in use is an error of
// the activation, not a silent thread), waits for datagrams and hands each to the driver's
// protocol with its arrival time, sends to the device at the address it last heard from (or a
// configured one), and counts in serial::LinkCounters what happens; the socket is common/net's. UDP
// has no connection: `connected` means bound, and losing the device is the protocol's stale
// deadline.
//
// Example (in a driver component that implements UdpLink::Protocol):
//   UdpLink link_{log(), *this};
//   link_.Start({.bind = "0.0.0.0", .port = 7781});   // Activate()
//   link_.Send(datagram, "SET_MODE", now);            // in a callback
#pragma once

#include <netinet/in.h>

#include <chrono>
#include <optional>
#include <string>
#include <string_view>
#include <thread>

#include "common/net/udp_socket.h"
#include "common/serial/link_health.h"
#include "plexus/log.h"
#include "plexus/status.h"

namespace plexus::hand::hub {

class UdpLink {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr Clock::time_point kNever = Clock::time_point::max();

  class Protocol {
   public:
    // The socket is bound: a new conversation.
    virtual void Connected(Clock::time_point now) = 0;
    // One datagram from the device.
    virtual void Received(std::string_view datagram, Clock::time_point now) = 0;
    // Deadlines and what is due; returns when to be called again at the latest.
    virtual Clock::time_point Serve(Clock::time_point now) = 0;
    // The thread stops: the last words to the device.
    virtual void Stopping(Clock::time_point now) = 0;

   protected:
    ~Protocol() = default;
  };

  struct Settings {
    std::string bind = "0.0.0.0";     // local IPv4 address
    int port = 0;                     // local port (0: any, for tests)
    std::optional<std::string> peer;  // the device's "ADDRESS:PORT" before it has spoken
  };

  UdpLink(const Logger& log, Protocol& protocol) : log_(log), protocol_(protocol) {}
  ~UdpLink() { Stop(); }
  UdpLink(const UdpLink&) = delete;
  UdpLink& operator=(const UdpLink&) = delete;

  // Binds (kUnavailable naming the address and the error when it cannot) and starts the thread.
  Status Start(Settings settings);
  void Stop();
  // The bound port (useful with port 0).
  int local_port() const { return local_port_; }

  serial::LinkCounters& counters() { return counters_; }
  const serial::LinkCounters& counters() const { return counters_; }

  // ---- For the protocol, on the link thread. ----
  const std::string& name() const { return name_; }  // "udp:0.0.0.0:7781"
  // The device's address is known (configured, or it has spoken).
  bool has_peer() const { return has_peer_; }
  bool stale() const { return counters_.stale.load(std::memory_order_relaxed); }
  bool SetStale(bool stale);
  // Sends to the device; false (counted as a send failure) before its address is known.
  bool Send(std::string_view datagram, const char* what, Clock::time_point now);
  void LogFault(Clock::time_point now, const char* format, ...)
      __attribute__((format(printf, 3, 4)));

 private:
  void Loop();

  const Logger& log_;
  Protocol& protocol_;
  serial::LinkCounters counters_;
  std::string name_;
  net::UdpSocket socket_;
  int stop_fd_ = -1;
  int local_port_ = 0;
  bool has_peer_ = false;
  sockaddr_in peer_{};
  serial::FaultLogLimiter fault_log_;
  std::thread thread_;
};

}  // namespace plexus::hand::hub
