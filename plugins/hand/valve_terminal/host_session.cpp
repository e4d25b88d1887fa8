#include "hand/valve_terminal/host_session.h"

#include <algorithm>

namespace plexus::hand::valve {

namespace {

using serial::LinkCounters;

}  // namespace

void HostSession::Command(const Pressures& pressure_pa, std::int64_t now_ns) {
  command_pa_ = pressure_pa;
  command_ns_ = now_ns;
}

std::optional<HostSession::Outgoing> HostSession::Due(std::int64_t now_ns) {
  if (!config_acknowledged_ && (!next_config_ns_ || now_ns >= *next_config_ns_)) {
    // A resent CONFIG keeps its seq only until a SETPOINT goes out after it; the echo names
    // the newest, so each send gets a new one.
    config_seq_ = ++tx_seq_;
    next_config_ns_ = now_ns + settings_.config_retry_ns;
    return Outgoing{Encode({.seq = config_seq_, .message = settings_.config}), "CONFIG"};
  }
  if (next_setpoint_ns_ && now_ns < *next_setpoint_ns_) return std::nullopt;
  next_setpoint_ns_ = std::max(next_setpoint_ns_.value_or(now_ns) + settings_.period_ns,
                               now_ns);  // no burst after a stall
  const bool fresh = command_ns_ && now_ns - *command_ns_ < settings_.host_watchdog_ns;
  if (!fresh && !host_safe_) ++counters_.host_watchdog_trips;
  host_safe_ = !fresh;
  Setpoint setpoint{.mode = fresh ? Mode::kPressure : Mode::kSafe};
  if (fresh) setpoint.pressure_pa = command_pa_;
  return Outgoing{Encode({.seq = ++tx_seq_, .message = setpoint}), "SETPOINT"};
}

HostSession::Outgoing HostSession::Vent() {
  host_safe_ = true;
  return {Encode({.seq = ++tx_seq_, .message = Setpoint{.mode = Mode::kSafe}}), "SETPOINT"};
}

std::int64_t HostSession::NextDue() const {
  std::int64_t next = next_setpoint_ns_.value_or(0);
  if (!config_acknowledged_) next = std::min(next, next_config_ns_.value_or(0));
  if (!link_.stale.load(std::memory_order_relaxed)) next = std::min(next, fresh_until_ns_);
  return next;
}

std::optional<State> HostSession::Received(std::string_view bytes, std::int64_t now_ns,
                                           std::string& error) {
  error.clear();
  const Decoded decoded = Decode(bytes);
  if (!decoded.ok) {
    error = decoded.error.message;
    switch (decoded.error.kind) {
      case ErrorKind::kShort:
      case ErrorKind::kBadLength:
        LinkCounters::Increment(link_.truncated);
        break;
      case ErrorKind::kBadVersion:
        ++counters_.bad_version;
        LinkCounters::Increment(link_.malformed);
        break;
      default:
        LinkCounters::Increment(link_.malformed);
        break;
    }
    LinkCounters::Increment(link_.bytes_discarded, bytes.size());
    return std::nullopt;
  }
  const auto* state = std::get_if<State>(&decoded.datagram.message);
  if (state == nullptr) {
    error = "a SETPOINT or CONFIG: the host writes those, the terminal answers with STATE";
    LinkCounters::Increment(link_.malformed);
    LinkCounters::Increment(link_.bytes_discarded, bytes.size());
    return std::nullopt;
  }
  const std::uint32_t seq = decoded.datagram.seq;
  // A stale link takes any seq: the terminal may have restarted its count.
  if (last_state_seq_ && !link_.stale.load(std::memory_order_relaxed)) {
    const auto ahead = static_cast<std::int32_t>(seq - *last_state_seq_);
    if (ahead <= 0) {
      error = "STATE seq " + std::to_string(seq) + " not after " +
              std::to_string(*last_state_seq_) + " (reordered or duplicated): dropped";
      ++counters_.stale_dropped;
      return std::nullopt;
    }
    if (ahead > 1) {
      LinkCounters::Increment(link_.sequence_gaps);
      LinkCounters::Increment(link_.frames_missed, static_cast<std::uint64_t>(ahead - 1));
    }
  }
  last_state_seq_ = seq;
  LinkCounters::Increment(link_.frames_ok);
  if (state->config_seq == config_seq_ && config_seq_ != 0) config_acknowledged_ = true;
  const bool tripped = (state->status & kStatusWatchdogTripped) != 0;
  if (tripped && !terminal_tripped_) ++counters_.terminal_watchdog_trips;
  terminal_tripped_ = tripped;
  fresh_until_ns_ = now_ns + settings_.stale_deadline_ns;
  link_.stale.store(false, std::memory_order_relaxed);
  return *state;
}

bool HostSession::CheckFreshness(std::int64_t now_ns) {
  if (link_.stale.load(std::memory_order_relaxed) || now_ns < fresh_until_ns_) return false;
  link_.stale.store(true, std::memory_order_relaxed);
  LinkCounters::Increment(link_.stale_events);
  // A terminal that restarted forgets the CONFIG: send it again once it answers.
  config_acknowledged_ = false;
  next_config_ns_.reset();
  return true;
}

}  // namespace plexus::hand::valve
