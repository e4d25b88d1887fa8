#include "pneunet/rig_driver/simulated_board.h"

#include <poll.h>
#include <unistd.h>

#include <algorithm>

namespace plexus::pneunet {

SimulatedBoard::SimulatedBoard(std::chrono::milliseconds watchdog) : watchdog_(watchdog) {
  thread_ = std::thread([this] { Run(); });
}

SimulatedBoard::~SimulatedBoard() { Hangup(); }

void SimulatedBoard::Hangup() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  pty_.Close();
}

void SimulatedBoard::Reset(std::uint32_t reset_cause) {
  std::lock_guard lock(mutex_);
  seq_ = 0;
  started_ = Clock::now();
  last_command_.reset();
  commanded_permille_ = 0;
  pty_.Write(
      rig::Encode(rig::Hello{.firmware = rig::kProtocolVersion, .reset_cause = reset_cause}));
}

void SimulatedBoard::SendReading(std::uint32_t adc) { SendReadingLine(adc, false); }

void SimulatedBoard::SendDamagedReading(std::uint32_t adc) { SendReadingLine(adc, true); }

void SimulatedBoard::SendReadingLine(std::uint32_t adc, bool damaged) {
  std::lock_guard lock(mutex_);
  const Clock::time_point now = Clock::now();
  const auto board_ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now - started_).count();
  std::string line = rig::Encode(rig::Reading{.seq = seq_++,
                                              .board_ms = static_cast<std::uint32_t>(board_ms),
                                              .adc = adc,
                                              .duty_permille = AppliedDuty(now)});
  if (damaged) {
    char& digit = line[line.size() - 2];  // the checksum's last: another hex digit, now wrong
    digit = digit == '0' ? '1' : '0';
  }
  pty_.Write(line);
}

void SimulatedBoard::SendRaw(std::string_view bytes) {
  std::lock_guard lock(mutex_);
  pty_.Write(bytes);
}

void SimulatedBoard::StartStreaming(std::chrono::milliseconds period) {
  stream_period_ms_ = period.count();
}

void SimulatedBoard::StopStreaming() { stream_period_ms_ = 0; }

std::uint32_t SimulatedBoard::AppliedDuty(Clock::time_point now) const {
  if (!last_command_ || now - *last_command_ > watchdog_) return 0;
  return commanded_permille_;
}

std::uint32_t SimulatedBoard::applied_duty_permille() const {
  std::lock_guard lock(mutex_);
  return AppliedDuty(Clock::now());
}

std::vector<SimulatedBoard::Command> SimulatedBoard::Commands() const {
  std::lock_guard lock(mutex_);
  return commands_;
}

std::optional<SimulatedBoard::Command> SimulatedBoard::WaitForCommand(
    const std::function<bool(const Command&)>& match, std::chrono::milliseconds timeout,
    Clock::time_point since) const {
  std::unique_lock lock(mutex_);
  std::optional<Command> found;
  std::size_t checked = 0;
  command_arrived_.wait_for(lock, timeout, [&] {
    for (; checked < commands_.size(); ++checked) {
      const Command& command = commands_[checked];
      if (command.received >= since && match(command)) {
        found = command;
        return true;
      }
    }
    return false;
  });
  return found;
}

void SimulatedBoard::Run() {
  Clock::time_point next_reading = Clock::now();
  std::vector<rig::StreamEvent> events;
  while (!stop_) {
    const std::int64_t period_ms = stream_period_ms_;
    Clock::time_point now = Clock::now();
    if (period_ms > 0 && now >= next_reading) {
      SendReading(adc_);
      next_reading = std::max(next_reading + std::chrono::milliseconds(period_ms), now);
    } else if (period_ms == 0) {
      next_reading = now;
    }
    // Waits of at most 10 ms: streaming may start at any time, and stop_ is polled.
    auto wait = std::chrono::milliseconds(10);
    if (period_ms > 0) {
      wait = std::min(wait, std::chrono::ceil<std::chrono::milliseconds>(next_reading - now));
    }
    pollfd input{.fd = pty_.master_fd(), .events = POLLIN, .revents = 0};
    ::poll(&input, 1, static_cast<int>(wait.count()));
    if ((input.revents & POLLIN) == 0) continue;
    char buffer[256];
    const ssize_t count = ::read(pty_.master_fd(), buffer, sizeof buffer);
    if (count <= 0) continue;
    now = Clock::now();
    events.clear();
    std::lock_guard lock(mutex_);
    framer_.Feed({buffer, static_cast<std::size_t>(count)}, events);
    for (const rig::StreamEvent& event : events) {
      const auto* received = std::get_if<rig::ReceivedFrame>(&event);
      if (received == nullptr) {
        ++faults_received_;
        continue;
      }
      const auto& command = std::get<rig::DutyCommand>(received->frame);
      commands_.push_back(
          {.received = now, .seq = command.seq, .duty_permille = command.duty_permille});
      last_command_ = now;
      commanded_permille_ = command.duty_permille;
    }
    command_arrived_.notify_all();
  }
}

}  // namespace plexus::pneunet
