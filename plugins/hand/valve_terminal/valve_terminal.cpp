#include "hand/valve_terminal/valve_terminal.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace plexus::hand {

namespace {

std::int64_t SteadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
std::int64_t Ns(double seconds) { return std::llround(seconds * 1e9); }

}  // namespace

ValveTerminal::ValveTerminal()
    : address_(DeclareString("address", {.default_value = "192.168.4.34",
                                         .doc = "the terminal's IPv4 address (Festo's hand's "
                                                "default)"})),
      port_(DeclareInteger("port", {.default_value = 7777,
                                    .min = 1,
                                    .max = 65535,
                                    .doc = "the terminal's UDP port (Festo's hand's)"})),
      local_address_(DeclareString("local_address",
                                   {.default_value = "0.0.0.0",
                                    .doc = "the host address to bind (0.0.0.0: every interface)"})),
      local_port_(DeclareInteger("local_port", {.default_value = 7776,
                                                .min = 0,
                                                .max = 65535,
                                                .doc = "the host's UDP port, which STATEs come "
                                                       "back to (Festo's host's; 0: any)"})),
      send_rate_(DeclareReal("send_rate", {.default_value = 200.0,
                                           .min = 1.0,
                                           .max = 1000.0,
                                           .unit = "Hz",
                                           .doc = "SETPOINT datagrams per second (Festo's host: "
                                                  "at most 200)"})),
      host_watchdog_(DeclareReal(
          "host_watchdog", {.default_value = 0.1,
                            .min = 0.001,
                            .max = 10.0,
                            .unit = "s",
                            .doc = "with no new sample on setpoints for this long, the host "
                                   "commands SAFE (vent) instead of repeating the last one"})),
      terminal_watchdog_ms_(DeclareInteger(
          "terminal_watchdog", {.default_value = 100,
                                .min = 1,
                                .max = 65535,
                                .unit = "ms",
                                .doc = "sent in CONFIG: the terminal vents after this long "
                                       "without a valid SETPOINT"})),
      stale_deadline_(DeclareReal("stale_deadline",
                                  {.default_value = 0.2,
                                   .min = 0.005,
                                   .max = 10.0,
                                   .unit = "s",
                                   .doc = "without a valid STATE for this long the outputs are "
                                          "stale: nothing is written and health.stale is set"})),
      min_pressure_(DeclareReal("min_pressure", {.default_value = 0.0,
                                                 .min = 0.0,
                                                 .unit = "Pa",
                                                 .doc = "gauge: the terminal clamps every "
                                                        "setpoint to at least this (CONFIG)"})),
      max_pressure_(DeclareReal("max_pressure", {.default_value = 2.0e5,
                                                 .min = 0.0,
                                                 .max = 1.0e6,
                                                 .unit = "Pa",
                                                 .doc = "gauge: the terminal clamps every "
                                                        "setpoint to at most this (CONFIG)"})),
      slew_limit_(DeclareReal("slew_limit", {.default_value = 4.0e6,
                                             .min = 1.0,
                                             .unit = "Pa/s",
                                             .doc = "the terminal ramps a setpoint no faster "
                                                    "(CONFIG; 4e6: 40 bar/s)"})),
      atmosphere_(DeclareReal("atmosphere",
                              {.default_value = valve::kStandardAtmospherePa,
                               .min = 5.0e4,
                               .max = 1.2e5,
                               .unit = "Pa",
                               .doc = "ambient pressure: absolute (wire) = gauge (graph) + this"})),
      setpoints_(DeclareInput<msg::ChamberPressures>(
          "setpoints",
          {.doc = "gauge Pa per DOF; silent for host_watchdog: SAFE is sent", .required = false})),
      measured_(DeclareOutput<msg::ChamberPressures>(
          "measured", {.doc = "the terminal's measured gauge pressures, one per STATE, stamped "
                              "when it came; nothing while stale"})),
      state_(DeclareOutput<msg::ValveTerminalState>(
          "state", {.doc = "the terminal's status, active setpoints and the watchdogs, one per "
                           "STATE"})),
      health_(DeclareOutput<msg::LinkHealth>(
          "health", {.doc = "link state and fault counters, every step"})) {
  SetPeriodicTrigger(kDefaultRateHz);
}

ValveTerminal::~ValveTerminal() { Stop(); }

Status ValveTerminal::CheckParameters() const {
  sockaddr_in ignored{};
  for (const auto& [name, value] :
       {std::pair{"address", &address_}, std::pair{"local_address", &local_address_}}) {
    if (Status status = net::UdpSocket::Resolve(*value, 0, ignored); !status.ok()) {
      return Status::InvalidArgument(std::string("parameter ") + name + ": " + status.message());
    }
  }
  if (min_pressure_ > max_pressure_) {
    return Status::InvalidArgument("parameter min_pressure (" + std::to_string(min_pressure_) +
                                   " Pa) is above max_pressure (" + std::to_string(max_pressure_) +
                                   " Pa)");
  }
  return Status::Ok();
}

Status ValveTerminal::Configure(const ConfigureContext& context) {
  if (context.simulated) {
    return Status::FailedPrecondition(
        "talks to the valve terminal over UDP on the wall clock, which a lockstep (--sim) run "
        "cannot wait for; run hand_valve_sim for a terminal on loopback and the graph on the wall "
        "clock");
  }
  if (Status status =
          net::UdpSocket::Resolve(address_, static_cast<std::uint16_t>(port_), terminal_);
      !status.ok()) {
    return status;
  }
  valve::Config config;
  config.watchdog_ms = static_cast<std::uint16_t>(terminal_watchdog_ms_);
  config.min_pa.fill(valve::ToAbsolute(min_pressure_, atmosphere_));
  config.max_pa.fill(valve::ToAbsolute(max_pressure_, atmosphere_));
  config.slew_pa_per_s.fill(static_cast<float>(slew_limit_));
  session_settings_ = {.period_ns = Ns(1.0 / send_rate_),
                       .host_watchdog_ns = Ns(host_watchdog_),
                       .stale_deadline_ns = Ns(stale_deadline_),
                       .config_retry_ns = Ns(0.1),
                       .config = config};
  return Status::Ok();
}

Status ValveTerminal::Activate() {
  counters_.Reset();
  commands_.Reset();
  readings_.Reset();
  last_state_ = {};
  if (Status status = socket_.Open(local_address_, static_cast<std::uint16_t>(local_port_));
      !status.ok()) {
    return Status::Unavailable("parameter local_address/local_port: " + status.message());
  }
  counters_.connected = true;
  serial::LinkCounters::Increment(counters_.connects);
  stop_ = false;
  thread_ = std::thread([this] { Run(); });
  log().Info("sending SETPOINTs to %s:%lld at %g Hz from UDP port %u", address_.c_str(),
             static_cast<long long>(port_), send_rate_, socket_.local_port());
  return Status::Ok();
}

StepResult ValveTerminal::Step(const StepContext& context) {
  if (setpoints_.HasNew()) {
    Command command;
    const msg::ChamberPressures& latest = setpoints_.Latest();
    for (std::size_t i = 0; i < valve::kChannels; ++i) {
      command.pressure_pa[i] = valve::ToAbsolute(latest.gauge_pa()[i], atmosphere_);
    }
    setpoints_.ForEachNew([](const msg::ChamberPressures&) {});
    commands_.Push(command);
  }
  const std::int64_t steady_now = SteadyNs();
  readings_.Drain([&](const Reading& reading) {
    const auto stamp = static_cast<std::uint64_t>(
        std::max<std::int64_t>(context.now_ns - (steady_now - reading.host_ns), 1));
    msg::ChamberPressures measured;
    measured.header().stamp_ns(stamp);
    for (std::size_t i = 0; i < valve::kChannels; ++i) {
      measured.gauge_pa()[i] = valve::ToGauge(reading.state.measured_pa[i], atmosphere_);
      last_state_.active_gauge_pa()[i] = valve::ToGauge(reading.state.active_pa[i], atmosphere_);
    }
    measured_.Write(measured);
    last_state_.header().stamp_ns(stamp);
    last_state_.terminal_time_us(reading.state.terminal_time_us);
    last_state_.status(reading.state.status);
    last_state_.terminal_safe(reading.state.mode == valve::Mode::kSafe);
    last_state_.host_safe(reading.host_safe);
    last_state_.config_acknowledged(reading.config_acknowledged);
    last_state_.supply_gauge_pa(valve::ToGauge(reading.state.supply_pa, atmosphere_));
    last_state_.exhaust_gauge_pa(valve::ToGauge(reading.state.exhaust_pa, atmosphere_));
    last_state_.host_watchdog_trips(reading.counters.host_watchdog_trips);
    last_state_.terminal_watchdog_trips(reading.counters.terminal_watchdog_trips);
    last_state_.stale_dropped(reading.counters.stale_dropped);
    last_state_.bad_version(reading.counters.bad_version);
    state_.Write(last_state_);
  });
  msg::LinkHealth health;
  counters_.CopyTo(health);
  health_.Write(health);
  return StepResult::kOk;
}

void ValveTerminal::Deactivate() { Stop(); }

void ValveTerminal::Stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  if (socket_.open()) {
    socket_.Close();
    counters_.connected = false;
  }
}

// ---- The network thread. ----

void ValveTerminal::Run() {
  valve::HostSession session(session_settings_, counters_);
  char buffer[valve::kMaxDatagramSize + 64];
  std::string error;
  while (!stop_.load(std::memory_order_relaxed)) {
    const std::int64_t now = SteadyNs();
    commands_.Drain([&](const Command& command) { session.Command(command.pressure_pa, now); });
    sockaddr_in from{};
    std::size_t datagram_size = 0;
    long got = 0;
    while ((got = socket_.Receive(buffer, sizeof buffer, from, datagram_size)) >= 0) {
      const std::optional<valve::State> state =
          session.Received({buffer, static_cast<std::size_t>(got)}, now, error);
      if (!state) {
        const auto steady = serial::FaultLogLimiter::Clock::now();
        if (const std::uint64_t left_out = fault_log_.Rollover(steady); left_out > 0) {
          log().Warn("%llu more datagram faults in the last second",
                     static_cast<unsigned long long>(left_out));
        }
        if (fault_log_.Admit(steady)) log().Warn("datagram from the terminal: %s", error.c_str());
        continue;
      }
      const Reading reading{.state = *state,
                            .host_ns = now,
                            .host_safe = session.host_safe(),
                            .config_acknowledged = session.config_acknowledged(),
                            .counters = session.counters()};
      if (!readings_.Push(reading) && readings_.dropped() == 1) {
        log().Error("queue full: the component has not stepped for %zu STATEs; dropping new ones",
                    readings_.kCapacity);
      }
    }
    if (session.CheckFreshness(now)) {
      log().Warn("no valid STATE from %s for %g s: outputs stale (nothing written)",
                 address_.c_str(), stale_deadline_);
    }
    const bool was_safe = session.host_safe();
    while (const auto outgoing = session.Due(now)) {
      if (socket_.SendTo(outgoing->bytes, terminal_)) {
        serial::LinkCounters::Increment(counters_.frames_sent);
      } else {
        serial::LinkCounters::Increment(counters_.send_failures);
      }
    }
    if (session.host_safe() && !was_safe) {
      log().Warn("no setpoints for %g s: commanding SAFE (vent)", host_watchdog_);
    }
    const std::int64_t wait_ns = session.NextDue() - SteadyNs();
    socket_.Wait(static_cast<int>(std::clamp<std::int64_t>((wait_ns + 999999) / 1000000, 0, 5)));
  }
  if (socket_.SendTo(session.Vent().bytes, terminal_)) {
    serial::LinkCounters::Increment(counters_.frames_sent);
  }
}

}  // namespace plexus::hand
