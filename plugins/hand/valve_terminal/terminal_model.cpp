#include "hand/valve_terminal/terminal_model.h"

#include <algorithm>
#include <cstdio>

namespace plexus::hand::valve {

namespace {

// Twelve loops whose ceiling is the supply: a chamber cannot go above it.
std::array<PressureLoop, kChannels> MakeLoops(PressureLoopParameters parameters,
                                              double supply_gauge_pa) {
  parameters.max_pa = supply_gauge_pa;
  std::array<PressureLoop, kChannels> loops{
      PressureLoop(parameters), PressureLoop(parameters), PressureLoop(parameters),
      PressureLoop(parameters), PressureLoop(parameters), PressureLoop(parameters),
      PressureLoop(parameters), PressureLoop(parameters), PressureLoop(parameters),
      PressureLoop(parameters), PressureLoop(parameters), PressureLoop(parameters)};
  return loops;
}

// seq is after `last` in a counter that wraps (ahead by less than half the range).
bool After(std::uint32_t seq, std::uint32_t last) {
  return static_cast<std::int32_t>(seq - last) > 0;
}

}  // namespace

Config TerminalModel::DefaultConfig(double atmosphere_pa) {
  Config config;
  config.watchdog_ms = 100;
  config.min_pa.fill(static_cast<float>(atmosphere_pa));
  config.max_pa.fill(static_cast<float>(atmosphere_pa + 2.0e5));
  config.slew_pa_per_s.fill(4.0e6F);
  return config;
}

TerminalModel::TerminalModel(Parameters parameters)
    : parameters_(parameters),
      config_(DefaultConfig(parameters.atmosphere_pa)),
      loops_(MakeLoops(parameters.loop, parameters.supply_gauge_pa)),
      sensor_(parameters.sensor, parameters.seed) {
  active_pa_.fill(static_cast<float>(parameters_.atmosphere_pa));
  requested_pa_ = active_pa_;
}

std::string TerminalModel::Receive(std::string_view datagram, std::int64_t now_ns) {
  const Decoded decoded = Decode(datagram);
  if (!decoded.ok) {
    ++counters_.refused;
    return decoded.error.message;
  }
  if (const auto* config = std::get_if<Config>(&decoded.datagram.message)) {
    const float supply_abs =
        static_cast<float>(parameters_.supply_gauge_pa + parameters_.atmosphere_pa);
    for (std::size_t i = 0; i < kChannels; ++i) {
      // p_max above supply - 0.1 bar cannot be reached (as Festo's VTEM says of its regulators).
      if (config->max_pa[i] > supply_abs - 1.0e4F) {
        ++counters_.refused;
        config_rejected_ = true;
        char text[160];
        std::snprintf(text, sizeof text,
                      "CONFIG seq %u: p_max[%zu] %.0f Pa is above the supply %.0f Pa less 0.1 bar",
                      decoded.datagram.seq, i, static_cast<double>(config->max_pa[i]),
                      static_cast<double>(supply_abs));
        return text;
      }
    }
    config_ = *config;
    config_seq_ = decoded.datagram.seq;
    config_rejected_ = false;
    ++counters_.configs;
    return {};
  }
  const auto* setpoint = std::get_if<Setpoint>(&decoded.datagram.message);
  if (setpoint == nullptr) {
    ++counters_.refused;
    return "a STATE: the terminal writes those, it does not take them";
  }
  if (seq_taken_ && !After(decoded.datagram.seq, seq_echo_)) {
    ++counters_.stale_dropped;
    return "SETPOINT seq " + std::to_string(decoded.datagram.seq) + " not after " +
           std::to_string(seq_echo_) + " (reordered or duplicated): dropped";
  }
  seq_taken_ = true;
  seq_echo_ = decoded.datagram.seq;
  mode_ = setpoint->mode;
  requested_pa_ = setpoint->pressure_pa;
  last_setpoint_ns_ = now_ns;
  watchdog_tripped_ = false;
  ++counters_.setpoints;
  return {};
}

void TerminalModel::CheckWatchdog(std::int64_t now_ns) {
  // Before any SETPOINT the terminal is SAFE already: it boots venting.
  if (watchdog_tripped_ || !seq_taken_) return;
  if (now_ns < last_setpoint_ns_ + std::int64_t{config_.watchdog_ms} * 1000000) return;
  mode_ = Mode::kSafe;
  watchdog_tripped_ = true;
  ++counters_.watchdog_trips;
}

Datagram TerminalModel::Advance(std::int64_t now_ns) {
  if (!started_) {
    started_ = true;
    now_ns_ = now_ns;
  }
  const double dt = std::max<std::int64_t>(now_ns - now_ns_, 0) * 1e-9;
  now_ns_ = std::max(now_ns_, now_ns);
  CheckWatchdog(now_ns_);
  const double atmosphere = parameters_.atmosphere_pa;
  std::uint16_t status = watchdog_tripped_ ? kStatusWatchdogTripped : 0;
  State state;
  double highest_max = 0.0;
  for (std::size_t i = 0; i < kChannels; ++i) {
    highest_max = std::max(highest_max, static_cast<double>(config_.max_pa[i]));
    // SAFE: the supply valve closed, the exhaust open: the chamber vents to the atmosphere.
    float target = mode_ == Mode::kSafe ? static_cast<float>(atmosphere) : requested_pa_[i];
    if (mode_ == Mode::kPressure) {
      const float clamped = std::clamp(target, config_.min_pa[i], config_.max_pa[i]);
      if (clamped != target) status |= kStatusClamped;
      target = clamped;
    }
    // The slew limit ramps the active setpoint; venting is never slowed by it.
    const float step = static_cast<float>(config_.slew_pa_per_s[i] * dt);
    float active = target;
    if (mode_ == Mode::kPressure && std::abs(target - active_pa_[i]) > step) {
      active = active_pa_[i] + (target > active_pa_[i] ? step : -step);
      status |= kStatusSlewLimited;
    }
    active_pa_[i] = active;
    loops_[i].Advance(active - atmosphere, dt);
    state.measured_pa[i] = static_cast<float>(sensor_.Measure(loops_[i].pressure_pa(), atmosphere));
  }
  if (parameters_.supply_gauge_pa + atmosphere < highest_max) status |= kStatusSupplyLow;
  if (config_rejected_) status |= kStatusConfigRejected;
  state.seq_echo = seq_echo_;
  state.config_seq = config_seq_;
  state.terminal_time_us = static_cast<std::uint64_t>(now_ns_ / 1000);
  state.status = status;
  state.mode = mode_;
  state.supply_pa = static_cast<float>(parameters_.supply_gauge_pa + atmosphere);
  state.exhaust_pa = static_cast<float>(atmosphere);
  state.active_pa = active_pa_;
  return {.seq = ++tx_seq_, .message = state};
}

std::array<double, kChannels> TerminalModel::pressures_gauge_pa() const {
  std::array<double, kChannels> pressures{};
  for (std::size_t i = 0; i < kChannels; ++i) pressures[i] = loops_[i].pressure_pa();
  return pressures;
}

}  // namespace plexus::hand::valve
