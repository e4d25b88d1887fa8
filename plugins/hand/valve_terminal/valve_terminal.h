// File: hand/valve_terminal/valve_terminal.h
//
// hand/ValveTerminal: the hand's valve terminal over UDP (PTP v1, PROTOCOL.md). Its setpoints
// input (gauge Pa) goes out as SETPOINT datagrams every send period; the terminal's STATEs come
// back as the measured output, the state output (status bits, active setpoints, watchdogs) and
// the health output (LinkHealth). A network thread runs HostSession on the steady clock; Step()
// only hands commands and readings through two lock-free queues. README.md has the watchdogs,
// the units and the failure modes.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "common/net/udp_socket.h"
#include "common/serial/link_health.h"
#include "common/serial/reading_queue.h"
#include "hand/valve_terminal/host_session.h"
#include "plexus/component.h"
#include "plexus/msg/diagnostics.h"
#include "plexus/msg/hand.h"

namespace plexus::hand {

class ValveTerminal final : public Component {
 public:
  static constexpr double kDefaultRateHz = 200.0;

  ValveTerminal();
  ~ValveTerminal() override;

  Status CheckParameters() const override;
  Status Configure(const ConfigureContext& context) override;
  Status Activate() override;
  StepResult Step(const StepContext& context) override;
  void Deactivate() override;

  Input<msg::ChamberPressures>& setpoints() { return setpoints_; }

 private:
  struct Reading {
    valve::State state;
    std::int64_t host_ns = 0;  // steady clock: when it came
    bool host_safe = false;
    bool config_acknowledged = false;
    valve::HostSession::Counters counters;
  };
  struct Command {
    valve::Pressures pressure_pa{};  // absolute
  };

  void Run();
  void Stop();

  const std::string& address_;
  const std::int64_t& port_;
  const std::string& local_address_;
  const std::int64_t& local_port_;
  const double& send_rate_;
  const double& host_watchdog_;
  const std::int64_t& terminal_watchdog_ms_;
  const double& stale_deadline_;
  const double& min_pressure_;
  const double& max_pressure_;
  const double& slew_limit_;
  const double& atmosphere_;
  Input<msg::ChamberPressures>& setpoints_;
  Output<msg::ChamberPressures>& measured_;
  Output<msg::ValveTerminalState>& state_;
  Output<msg::LinkHealth>& health_;

  valve::HostSession::Settings session_settings_;
  sockaddr_in terminal_{};
  net::UdpSocket socket_;
  serial::LinkCounters counters_;
  serial::FaultLogLimiter fault_log_;
  serial::ReadingQueue<Command, 16> commands_;   // Step() -> thread
  serial::ReadingQueue<Reading, 256> readings_;  // thread -> Step(): 1.3 s of 200 Hz STATEs
  msg::ValveTerminalState last_state_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace plexus::hand
