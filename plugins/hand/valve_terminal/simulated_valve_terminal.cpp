#include "hand/valve_terminal/simulated_valve_terminal.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string_view>
#include <variant>

namespace plexus::hand::valve {

namespace {

std::int64_t SteadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

SimulatedValveTerminal::SimulatedValveTerminal(Settings settings)
    : settings_(std::move(settings)), model_(settings_.model) {}

Status SimulatedValveTerminal::Start() {
  if (Status status = socket_.Open(settings_.address, settings_.port); !status.ok()) return status;
  stop_ = false;
  thread_ = std::thread([this] { Run(); });
  return Status::Ok();
}

void SimulatedValveTerminal::Stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  socket_.Close();
}

TerminalModel::Counters SimulatedValveTerminal::counters() const {
  const std::lock_guard lock(mutex_);
  return model_.counters();
}
std::array<double, kChannels> SimulatedValveTerminal::pressures_gauge_pa() const {
  const std::lock_guard lock(mutex_);
  return model_.pressures_gauge_pa();
}
Mode SimulatedValveTerminal::mode() const {
  const std::lock_guard lock(mutex_);
  return model_.mode();
}

void SimulatedValveTerminal::Send(const std::string& bytes) {
  if (host_known_) socket_.SendTo(bytes, host_);
}

void SimulatedValveTerminal::Run() {
  const auto period = static_cast<std::int64_t>(std::llround(settings_.period_s * 1e9));
  std::int64_t next_state = SteadyNs();
  char buffer[kMaxDatagramSize + 64];
  while (!stop_.load()) {
    const std::int64_t now = SteadyNs();
    const Fault fault = fault_.load();
    if (fault == Fault::kSilent) {
      // Off the network: what the host sends is lost, the model still runs (and its watchdog).
      sockaddr_in from{};
      std::size_t datagram_size = 0;
      while (socket_.Receive(buffer, sizeof buffer, from, datagram_size) >= 0) {
      }
    } else {
      sockaddr_in from{};
      std::size_t datagram_size = 0;
      long got = 0;
      while ((got = socket_.Receive(buffer, sizeof buffer, from, datagram_size)) >= 0) {
        const std::int64_t received_ns = SteadyNs();
        const std::string_view bytes(buffer, static_cast<std::size_t>(got));
        const std::lock_guard lock(mutex_);
        if (model_.Receive(bytes, now).empty()) {
          host_ = from;
          host_known_ = true;
          if (settings_.on_setpoint) {
            const Decoded decoded = Decode(bytes);
            if (const auto* setpoint = std::get_if<Setpoint>(&decoded.datagram.message)) {
              settings_.on_setpoint(received_ns, decoded.datagram.seq, *setpoint);
            }
          }
        }
      }
    }
    if (now >= next_state) {
      next_state = std::max(next_state + period, now);
      std::string bytes;
      {
        const std::lock_guard lock(mutex_);
        bytes = Encode(model_.Advance(now));
      }
      switch (fault) {
        case Fault::kNone:
          Send(bytes);
          break;
        case Fault::kSilent:
          break;
        case Fault::kGarbage: {
          std::string garbage(1 + garbage_seed_ % kMaxDatagramSize, '\0');
          for (char& c : garbage) {
            garbage_seed_ ^= garbage_seed_ << 13;
            garbage_seed_ ^= garbage_seed_ >> 7;
            garbage_seed_ ^= garbage_seed_ << 17;
            c = static_cast<char>(garbage_seed_);
          }
          Send(garbage);
          break;
        }
        case Fault::kBadVersion:
          bytes[2] = static_cast<char>(kVersion + 1);
          Send(bytes);
          break;
        case Fault::kDuplicate:
          Send(bytes);
          Send(bytes);
          break;
        case Fault::kReorder:
          if (held_.empty()) {
            held_ = bytes;
          } else {
            Send(bytes);
            Send(held_);
            held_.clear();
          }
          break;
      }
    }
    const std::int64_t wait_ns = next_state - SteadyNs();
    socket_.Wait(static_cast<int>(std::clamp<std::int64_t>((wait_ns + 999999) / 1000000, 0, 5)));
  }
}

}  // namespace plexus::hand::valve
