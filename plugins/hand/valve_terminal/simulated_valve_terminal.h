// File: hand/valve_terminal/simulated_valve_terminal.h
//
// The simulated valve terminal on a UDP socket: a thread runs TerminalModel on the steady clock,
// takes the host's datagrams and sends a STATE every period to the address the last valid
// SETPOINT or CONFIG came from. Faults to inject while it runs: silence (it neither reads nor
// sends), garbage datagrams, another protocol version, STATEs duplicated or swapped in pairs.
#pragma once

#include <netinet/in.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "common/net/udp_socket.h"
#include "hand/valve_terminal/terminal_model.h"

namespace plexus::hand::valve {

class SimulatedValveTerminal {
 public:
  enum class Fault { kNone, kSilent, kGarbage, kBadVersion, kDuplicate, kReorder };

  struct Settings {
    TerminalModel::Parameters model;
    std::string address = "127.0.0.1";
    std::uint16_t port = 0;  // 0: the kernel picks (port())
    double period_s = 0.005;
    // Called on the terminal's thread for each SETPOINT the model took, with the steady clock
    // (CLOCK_MONOTONIC, ns) just after the datagram's receive returned: the latency benchmark's
    // stamps (hand_valve_sim --setpoint-log). Under the terminal's lock: it must not call it.
    std::function<void(std::int64_t received_ns, std::uint32_t seq, const Setpoint&)> on_setpoint;
  };

  explicit SimulatedValveTerminal(Settings settings);
  ~SimulatedValveTerminal() { Stop(); }

  Status Start();
  void Stop();
  std::uint16_t port() const { return socket_.local_port(); }
  // The fault played from now on, every datagram (kNone: none).
  void Inject(Fault fault) { fault_.store(fault); }

  // A copy of what the model counted and the chambers' true pressures, under the lock.
  TerminalModel::Counters counters() const;
  std::array<double, kChannels> pressures_gauge_pa() const;
  Mode mode() const;

 private:
  void Run();
  void Send(const std::string& bytes);

  Settings settings_;
  net::UdpSocket socket_;
  mutable std::mutex mutex_;
  TerminalModel model_;
  std::atomic<Fault> fault_{Fault::kNone};
  std::atomic<bool> stop_{false};
  sockaddr_in host_{};
  bool host_known_ = false;
  std::string held_;  // kReorder: the STATE sent after the next one
  std::uint64_t garbage_seed_ = 0x9E3779B97F4A7C15ULL;
  std::thread thread_;
};

}  // namespace plexus::hand::valve
