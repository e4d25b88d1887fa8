// File: hand/valve_terminal/host_session.h
//
// The host's side of PTP v1 on an injected clock (nanoseconds of a monotonic clock): what to send
// when, and what a received datagram means. hand/ValveTerminal's network thread runs it on the
// steady clock; the tests step it by hand.
//   Sending: CONFIG until a STATE echoes its seq (again every config_retry), then a SETPOINT every
//   period: PRESSURE with the last command while that is younger than the host watchdog, SAFE
//   otherwise (never the last setpoint repeated for ever).
//   Receiving: a STATE newer than the last taken is a reading; malformed ones, other versions and
//   reordered or duplicated ones are counted in LinkCounters and the session's own counters, never
//   taken. Without a reading for stale_deadline the link is stale (counted once per episode).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "common/serial/link_health.h"
#include "hand/valve_terminal/valve_protocol.h"

namespace plexus::hand::valve {

class HostSession {
 public:
  struct Settings {
    std::int64_t period_ns = 5000000;            // a SETPOINT every 5 ms (Festo's host: >= 5 ms)
    std::int64_t host_watchdog_ns = 100000000;   // the command's age at which SAFE is sent
    std::int64_t stale_deadline_ns = 200000000;  // Festo's host declares the link lost at 200 ms
    std::int64_t config_retry_ns = 100000000;
    Config config;
  };
  // What the session counts beyond LinkCounters.
  struct Counters {
    std::uint64_t host_watchdog_trips = 0;
    std::uint64_t terminal_watchdog_trips = 0;  // STATEs whose watchdog bit came on
    std::uint64_t stale_dropped = 0;
    std::uint64_t bad_version = 0;
  };
  // A datagram due now.
  struct Outgoing {
    std::string bytes;
    const char* what = "";  // "SETPOINT", "CONFIG"
  };

  HostSession(Settings settings, serial::LinkCounters& link) : settings_(settings), link_(link) {}

  // A new command (absolute pascal) at `now_ns`: it feeds the host watchdog.
  void Command(const Pressures& pressure_pa, std::int64_t now_ns);
  // The next datagram due at `now_ns`, if one is; call until none is.
  std::optional<Outgoing> Due(std::int64_t now_ns);
  // A SAFE SETPOINT now, whatever the command: the last words of a host that stops, so that the
  // terminal vents at once rather than at its watchdog.
  Outgoing Vent();
  // When something is due next (a send, the watchdog, the stale deadline).
  std::int64_t NextDue() const;
  // A datagram from the terminal: the STATE to publish, if it is one to take. `error` gets why
  // the datagram was refused (empty when it was not).
  std::optional<State> Received(std::string_view bytes, std::int64_t now_ns, std::string& error);
  // Marks the link stale once no reading came for the stale deadline; true when it just went.
  bool CheckFreshness(std::int64_t now_ns);

  bool host_safe() const { return host_safe_; }
  bool config_acknowledged() const { return config_acknowledged_; }
  const Counters& counters() const { return counters_; }

 private:
  Settings settings_;
  serial::LinkCounters& link_;
  Pressures command_pa_{};
  std::optional<std::int64_t> command_ns_;
  bool host_safe_ = true;  // nothing commanded yet: SAFE
  std::uint32_t tx_seq_ = 0;
  std::uint32_t config_seq_ = 0;
  bool config_acknowledged_ = false;
  std::optional<std::int64_t> next_config_ns_;
  std::optional<std::int64_t> next_setpoint_ns_;
  std::optional<std::uint32_t> last_state_seq_;
  bool terminal_tripped_ = false;
  std::int64_t fresh_until_ns_ = 0;
  Counters counters_;
};

}  // namespace plexus::hand::valve
