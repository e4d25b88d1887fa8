// File: hand/valve_terminal/terminal_model.h
//
// The simulated valve terminal's behaviour on an injected clock (nanoseconds of any monotonic
// clock): it takes datagrams (SETPOINT, CONFIG), refuses the malformed ones and the SETPOINTs
// older than or equal to one it took (reordered, duplicated), clamps and slew-limits the
// setpoints, closes twelve pressure loops (the simulated hand's PressureLoop, with the supply as
// its ceiling; PressureSensor) and writes STATE. Its
// watchdog: no valid SETPOINT for watchdog_ms and it goes SAFE (supply closed, exhaust open:
// every setpoint 0 gauge) until the next one. No threads, no I/O: SimulatedValveTerminal runs it
// on loopback UDP, the tests step it by hand.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "hand/simulated_hand/pressure_loop.h"
#include "hand/valve_terminal/pressure_sensor.h"
#include "hand/valve_terminal/valve_protocol.h"

namespace plexus::hand::valve {

class TerminalModel {
 public:
  struct Parameters {
    PressureLoopParameters loop;  // max_pa: the supply (below)
    PressureSensor::Parameters sensor;
    double atmosphere_pa = kStandardAtmospherePa;
    double supply_gauge_pa = 4.0e5;  // 5 bar absolute: Festo's 2.0 terminal "works best with 5.5"
    std::uint64_t seed = 1;
  };
  // What the terminal counted since it started.
  struct Counters {
    std::uint64_t setpoints = 0;      // SETPOINTs taken
    std::uint64_t configs = 0;        // CONFIGs taken
    std::uint64_t refused = 0;        // datagrams that did not decode, or CONFIGs refused
    std::uint64_t stale_dropped = 0;  // SETPOINTs older than or equal to the last taken
    std::uint64_t watchdog_trips = 0;
  };

  explicit TerminalModel(Parameters parameters);

  // The defaults before any CONFIG: every channel [atmosphere, atmosphere + 2 bar], 40 bar/s,
  // a 100 ms watchdog.
  static Config DefaultConfig(double atmosphere_pa);

  // A datagram from the host at `now_ns`. Empty when taken; otherwise why not (the decoder's
  // error with its byte offset, or the CONFIG's refusal).
  std::string Receive(std::string_view datagram, std::int64_t now_ns);
  // Integrates the loops up to `now_ns` (not before the last call) and returns the STATE.
  Datagram Advance(std::int64_t now_ns);

  const Counters& counters() const { return counters_; }
  const Config& config() const { return config_; }
  Mode mode() const { return mode_; }
  // The chambers' true gauge pressures (the sensor's readings are in STATE).
  std::array<double, kChannels> pressures_gauge_pa() const;

 private:
  void CheckWatchdog(std::int64_t now_ns);

  Parameters parameters_;
  Config config_;
  std::array<PressureLoop, kChannels> loops_;
  PressureSensor sensor_;
  Mode mode_ = Mode::kSafe;
  Pressures requested_pa_{};       // absolute, as the last SETPOINT asked
  Pressures active_pa_{};          // absolute, after clamps and slew
  bool watchdog_tripped_ = false;  // SAFE by the watchdog, until the next SETPOINT
  std::uint32_t seq_echo_ = 0;
  bool seq_taken_ = false;
  std::uint32_t config_seq_ = 0;
  std::uint32_t tx_seq_ = 0;
  std::int64_t last_setpoint_ns_ = 0;
  std::int64_t now_ns_ = 0;
  bool started_ = false;
  bool config_rejected_ = false;
  Counters counters_;
};

}  // namespace plexus::hand::valve
