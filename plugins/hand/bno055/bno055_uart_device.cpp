// File: hand/bno055/bno055_uart_device.cpp
#include "hand/bno055/bno055_uart_device.h"

#include <poll.h>
#include <unistd.h>

namespace plexus::hand::bno055 {

void Bno055UartDevice::Reply(std::string_view reply, std::string& out) {
  const UartFault fault = fault_;
  fault_ = UartFault::kNone;
  if (silent_ || fault == UartFault::kSilence) return;
  switch (fault) {
    case UartFault::kGarbage:
      out += kGarbage;
      out += reply;
      return;
    case UartFault::kTruncate:
      out += reply.substr(0, std::max<std::size_t>(1, reply.size() / 2));
      return;
    case UartFault::kStatus:
      out += static_cast<char>(kStatusResponse);
      out += static_cast<char>(fault_status_);
      return;
    default:
      out += reply;
  }
}

void Bno055UartDevice::StatusReply(UartStatus status, std::string& out) {
  const char reply[2] = {static_cast<char>(kStatusResponse), static_cast<char>(status)};
  Reply(std::string_view(reply, 2), out);
}

void Bno055UartDevice::Drop() {
  command_.clear();
  dropping_burst_ = true;
}

void Bno055UartDevice::Receive(Time now, std::string_view bytes, std::string& out) {
  Advance(now, out);
  if (now - last_byte_ >= kBackToBackGap) {
    burst_ = 0;
    dropping_burst_ = false;
  }
  last_byte_ = now;
  if (!model_.Responsive(now)) return;  // booting: deaf
  for (const char c : bytes) {
    const auto byte = static_cast<std::uint8_t>(c);
    if (++burst_ > kMaxBackToBack && !dropping_burst_) {
      ++overruns_;
      Drop();
      StatusReply(UartStatus::kBusOverRunError, out);
    }
    if (dropping_burst_) continue;
    command_ += c;
    if (command_.size() == 1 && byte != kStartByte) {
      Drop();
      StatusReply(UartStatus::kWrongStartByte, out);
    } else if (command_.size() == 2 && byte != kReadCommand && byte != kWriteCommand) {
      Drop();
      StatusReply(UartStatus::kWrongStartByte, out);
    } else if (command_.size() == 4 && (byte == 0 || byte > kMaxTransfer)) {
      Drop();
      StatusReply(byte == 0 ? UartStatus::kMinLengthError : UartStatus::kMaxLengthError, out);
    } else if (command_.size() >= 4) {
      const auto length = static_cast<std::uint8_t>(command_[3]);
      const bool write = static_cast<std::uint8_t>(command_[1]) == kWriteCommand;
      if (command_.size() == (write ? 4u + length : 4u)) Execute(now, out);
    }
  }
}

void Bno055UartDevice::Execute(Time now, std::string& out) {
  burst_ = 0;  // a complete command ends a burst: the next starts after the reply
  const auto reg = static_cast<std::uint8_t>(command_[2]);
  const auto length = static_cast<std::uint8_t>(command_[3]);
  const bool write = static_cast<std::uint8_t>(command_[1]) == kWriteCommand;
  if (write) {
    for (std::size_t i = 0; i < length; ++i) data_[i] = static_cast<std::uint8_t>(command_[4 + i]);
    command_.clear();
    const UartStatus status = model_.Write(now, reg, std::span(data_.data(), length));
    if (model_.Responsive(now)) StatusReply(status, out);  // a reset answers nothing
    return;
  }
  command_.clear();
  const UartStatus status = model_.Read(now, reg, std::span(data_.data(), length));
  if (status != UartStatus::kWriteSuccess) {
    StatusReply(status, out);
    return;
  }
  // Bounded by kMaxTransfer + 2: the reserved capacity of a caller's buffer.
  char reply[kMaxTransfer + 2];
  reply[0] = static_cast<char>(kReadResponse);
  reply[1] = static_cast<char>(length);
  for (std::size_t i = 0; i < length; ++i) reply[2 + i] = static_cast<char>(data_[i]);
  Reply(std::string_view(reply, 2u + length), out);
}

void Bno055UartDevice::Advance(Time now, std::string& out) {
  if (!command_.empty() && now - last_byte_ > kRxTimeout) {
    command_.clear();
    if (model_.Responsive(now)) StatusReply(UartStatus::kReceiveCharacterTimeout, out);
  }
}

SimulatedUartLine::SimulatedUartLine(const ModelOptions& options)
    : model_(options), device_(model_) {
  model_.PowerOn(now_ - kBootTime);  // booted at time 0
  pending.reserve(512);
}

Status SimulatedUartLine::Send(std::string_view bytes) {
  Until(now_);
  device_.Receive(now_, bytes, pending);
  Until(now_ + static_cast<std::int64_t>(bytes.size()) * kByteTime);
  return Status::Ok();
}

void SimulatedUartLine::Until(Time t) {
  // Steps of at most 1 ms, so that the receiver's timeout and the chip's samples fall in order.
  while (now_ < t) {
    now_ = std::min(t, now_ + std::chrono::milliseconds(1));
    model_.Step(now_, truth);
    device_.Advance(now_, pending);
  }
}

Status SimulatedUartLine::Receive(std::string& into, std::chrono::microseconds timeout) {
  const Time deadline = now_ + timeout;
  while (pending.empty() && now_ < deadline) {
    Until(std::min(deadline, now_ + std::chrono::milliseconds(1)));
  }
  // The bytes take their time on the wire.
  Until(now_ + static_cast<std::int64_t>(pending.size()) * kByteTime);
  into += pending;
  pending.clear();
  return Status::Ok();
}

std::size_t SimulatedUartLine::Discard() {
  const std::size_t dropped = pending.size();
  pending.clear();
  return dropped;
}

PtyBno055::PtyBno055(const ModelOptions& options)
    : pty_("simulated BNO055"), model_(options), device_(model_) {
  model_.PowerOn(Now() - kBootTime);
  thread_ = std::thread([this] { Run(); });
}

PtyBno055::~PtyBno055() {
  stop_ = true;
  thread_.join();
  pty_.Close();
}

Bno055Model::Time PtyBno055::Now() {
  return std::chrono::duration_cast<Bno055Model::Time>(
      std::chrono::steady_clock::now().time_since_epoch());
}

void PtyBno055::set_truth(const Truth& truth) {
  std::lock_guard lock(mutex_);
  truth_ = truth;
}

void PtyBno055::InjectFault(UartFault fault, std::uint8_t status) {
  std::lock_guard lock(mutex_);
  device_.InjectFault(fault, status);
}

void PtyBno055::set_silent(bool silent) {
  std::lock_guard lock(mutex_);
  device_.set_silent(silent);
}

void PtyBno055::PowerCycle() {
  std::lock_guard lock(mutex_);
  model_.PowerOn(Now());
}

OperatingMode PtyBno055::mode() {
  std::lock_guard lock(mutex_);
  return model_.mode();
}

CalibrationOffsets PtyBno055::active_offsets() {
  std::lock_guard lock(mutex_);
  return model_.active_offsets();
}

void PtyBno055::Run() {
  std::string replies;
  char buffer[256];
  while (!stop_) {
    pollfd input{.fd = pty_.master_fd(), .events = POLLIN, .revents = 0};
    ::poll(&input, 1, 1);
    const ssize_t count =
        (input.revents & POLLIN) != 0 ? ::read(pty_.master_fd(), buffer, sizeof buffer) : 0;
    replies.clear();
    {
      std::lock_guard lock(mutex_);
      const Bno055Model::Time now = Now();
      model_.Step(now, truth_);
      if (count > 0) {
        device_.Receive(now, std::string_view(buffer, static_cast<std::size_t>(count)), replies);
      }
      device_.Advance(now, replies);
    }
    if (!replies.empty()) pty_.Write(replies);
  }
}

}  // namespace plexus::hand::bno055
