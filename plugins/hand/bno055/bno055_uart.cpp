// File: hand/bno055/bno055_uart.cpp
#include "hand/bno055/bno055_uart.h"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <thread>

#include "plexus/result.h"

namespace plexus::hand::bno055 {
namespace {

std::string Hex(std::uint8_t value) {
  char text[8];
  std::snprintf(text, sizeof text, "0x%02X", value);
  return text;
}

ParsedReply Failed(ReplyFault fault, std::size_t offset, std::size_t consumed, std::string what) {
  ParsedReply reply;
  reply.state = ParsedReply::State::kFailed;
  reply.fault = fault;
  reply.offset = offset;
  reply.consumed = consumed;
  reply.message = "byte " + std::to_string(offset) + ": " + std::move(what);
  return reply;
}

}  // namespace

std::string UartStatusName(std::uint8_t status) {
  static constexpr std::array<std::string_view, 11> kNames = {"",
                                                              "WRITE_SUCCESS",
                                                              "READ_FAIL",
                                                              "WRITE_FAIL",
                                                              "REGMAP_INVALID_ADDRESS",
                                                              "REGMAP_WRITE_DISABLED",
                                                              "WRONG_START_BYTE",
                                                              "BUS_OVER_RUN_ERROR",
                                                              "MAX_LENGTH_ERROR",
                                                              "MIN_LENGTH_ERROR",
                                                              "RECEIVE_CHARACTER_TIMEOUT"};
  if (status == 0 || status >= kNames.size()) return "unknown status " + Hex(status);
  return std::string(kNames[status]);
}

bool IsRetriable(std::uint8_t status) {
  switch (static_cast<UartStatus>(status)) {
    case UartStatus::kReadFail:
    case UartStatus::kWriteFail:
    case UartStatus::kWrongStartByte:
    case UartStatus::kBusOverRunError:
    case UartStatus::kReceiveCharacterTimeout:
      return true;
    default:
      return false;
  }
}

std::string EncodeWrite(std::uint8_t reg, std::span<const std::uint8_t> data) {
  std::string command = {static_cast<char>(kStartByte), static_cast<char>(kWriteCommand),
                         static_cast<char>(reg), static_cast<char>(data.size())};
  command.append(reinterpret_cast<const char*>(data.data()), data.size());
  return command;
}

std::string EncodeRead(std::uint8_t reg, std::uint8_t length) {
  return {static_cast<char>(kStartByte), static_cast<char>(kReadCommand), static_cast<char>(reg),
          static_cast<char>(length)};
}

ParsedReply ParseReply(std::string_view bytes, std::size_t read_length) {
  ParsedReply incomplete;
  if (bytes.empty()) return incomplete;
  const auto byte = [&](std::size_t i) { return static_cast<std::uint8_t>(bytes[i]); };
  const std::uint8_t first = byte(0);
  if (first == kStatusResponse) {
    if (bytes.size() < 2) return incomplete;
    const std::uint8_t status = byte(1);
    ParsedReply reply;
    if (status == static_cast<std::uint8_t>(UartStatus::kWriteSuccess) && read_length == 0) {
      reply.state = ParsedReply::State::kComplete;
      reply.consumed = 2;
      reply.status = status;
      return reply;
    }
    if (status == static_cast<std::uint8_t>(UartStatus::kWriteSuccess)) {
      reply = Failed(ReplyFault::kMalformed, 1, 2, "WRITE_SUCCESS (EE 01) in answer to a read");
    } else {
      reply =
          Failed(ReplyFault::kStatus, 1, 2, "status " + Hex(status) + " " + UartStatusName(status));
    }
    reply.status = status;
    return reply;
  }
  if (first == kReadResponse) {
    if (read_length == 0) {
      return Failed(ReplyFault::kMalformed, 0, 1, "a read response (BB) in answer to a write");
    }
    if (bytes.size() < 2) return incomplete;
    if (byte(1) != read_length) {
      return Failed(ReplyFault::kMalformed, 1, 2,
                    "read response of " + std::to_string(byte(1)) + " bytes where " +
                        std::to_string(read_length) + " were asked");
    }
    if (bytes.size() < 2 + read_length) return incomplete;
    ParsedReply reply;
    reply.state = ParsedReply::State::kComplete;
    reply.consumed = 2 + read_length;
    return reply;
  }
  return Failed(ReplyFault::kGarbage, 0, 1, Hex(first) + " starts no reply (expected BB or EE)");
}

Status FdTransport::Send(std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t written = ::write(fd_, bytes.data(), bytes.size());
    if (written < 0 && errno == EAGAIN) {
      pollfd out{.fd = fd_, .events = POLLOUT, .revents = 0};
      ::poll(&out, 1, 100);
      continue;
    }
    if (written < 0) return Status::Unavailable(std::string("write: ") + std::strerror(errno));
    bytes.remove_prefix(static_cast<std::size_t>(written));
  }
  return Status::Ok();
}

Status FdTransport::Receive(std::string& into, std::chrono::microseconds timeout) {
  pollfd in{.fd = fd_, .events = POLLIN, .revents = 0};
  const int ready = ::poll(&in, 1, static_cast<int>((timeout.count() + 999) / 1000));
  if (ready < 0 && errno != EINTR) {
    return Status::Unavailable(std::string("poll: ") + std::strerror(errno));
  }
  if (ready <= 0) return Status::Ok();
  if ((in.revents & (POLLHUP | POLLERR)) != 0 && (in.revents & POLLIN) == 0) {
    return Status::Unavailable("the serial line hung up");
  }
  char buffer[256];
  const ssize_t count = ::read(fd_, buffer, sizeof buffer);
  if (count < 0 && errno != EAGAIN) {
    return Status::Unavailable(std::string("read: ") + std::strerror(errno));
  }
  if (count > 0) into.append(buffer, static_cast<std::size_t>(count));
  return Status::Ok();
}

void FdTransport::Pause(std::chrono::microseconds duration) {
  std::this_thread::sleep_for(duration);
}

std::size_t FdTransport::Discard() {
  std::size_t dropped = 0;
  char buffer[256];
  for (ssize_t count; (count = ::read(fd_, buffer, sizeof buffer)) > 0;) {
    dropped += static_cast<std::size_t>(count);
  }
  return dropped;
}

UartBus::UartBus(ByteTransport& transport, const UartTiming& timing)
    : transport_(transport), timing_(timing) {
  received_.reserve(2 * kMaxTransfer);
}

Status UartBus::SendChunked(std::string_view command) {
  const std::size_t chunk = timing_.chunk_size == 0 ? command.size() : timing_.chunk_size;
  for (std::size_t at = 0; at < command.size(); at += chunk) {
    if (at > 0) transport_.Pause(timing_.chunk_pause);
    PLEXUS_RETURN_IF_ERROR(transport_.Send(command.substr(at, chunk)));
  }
  return Status::Ok();
}

ParsedReply UartBus::Attempt(std::string_view command, std::size_t read_length) {
  counts_.bytes_discarded += transport_.Discard();
  received_.clear();
  if (Status sent = SendChunked(command); !sent.ok()) {
    return Failed(ReplyFault::kTimeout, 0, 0, sent.message());
  }
  std::chrono::microseconds timeout = timing_.response_timeout;
  for (;;) {
    const std::size_t before = received_.size();
    if (Status got = transport_.Receive(received_, timeout); !got.ok()) {
      return Failed(ReplyFault::kTimeout, received_.size(), received_.size(), got.message());
    }
    ParsedReply reply = ParseReply(received_, read_length);
    if (reply.state != ParsedReply::State::kIncomplete) return reply;
    if (received_.size() == before) {  // the timeout passed with nothing new
      if (received_.empty()) {
        return Failed(ReplyFault::kTimeout, 0, 0,
                      "no reply within " + std::to_string(timeout.count() / 1000) + " ms");
      }
      return Failed(ReplyFault::kTruncated, received_.size(), received_.size(),
                    "reply cut short after " + std::to_string(received_.size()) + " bytes");
    }
    timeout = timing_.inter_byte_timeout;
  }
}

void UartBus::Count(const ParsedReply& reply) {
  switch (reply.fault) {
    case ReplyFault::kNone:
      break;
    case ReplyFault::kGarbage:
      ++counts_.garbage;
      break;
    case ReplyFault::kMalformed:
      ++counts_.malformed;
      break;
    case ReplyFault::kStatus:
      ++counts_.status[reply.status < 0x0F ? reply.status : 0x0F];
      break;
    case ReplyFault::kTruncated:
      ++counts_.truncated;
      break;
    case ReplyFault::kTimeout:
      ++counts_.timeouts;
      break;
  }
}

Status UartBus::Transact(std::string_view what, std::string_view command, std::size_t read_length) {
  ++counts_.transactions;
  ParsedReply reply;
  int attempt = 0;
  while (attempt < timing_.attempts) {
    if (attempt > 0) {
      ++counts_.retries;
      transport_.Pause(timing_.retry_pause);
    }
    ++attempt;
    ++counts_.attempts;
    reply = Attempt(command, read_length);
    Count(reply);
    // What came after the reply (or after its first bad byte) belongs to no command.
    counts_.bytes_discarded += received_.size() - std::min(received_.size(), reply.consumed);
    if (reply.state == ParsedReply::State::kComplete) return Status::Ok();
    if (reply.fault == ReplyFault::kStatus && !IsRetriable(reply.status)) break;
  }
  ++counts_.failures;
  const std::string text = std::string(what) + ": " + reply.message + " (after " +
                           std::to_string(attempt) + (attempt == 1 ? " attempt)" : " attempts)");
  if (reply.fault == ReplyFault::kTimeout) return Status::Unavailable(text);
  if (reply.fault == ReplyFault::kStatus) return Status::FailedPrecondition(text);
  return Status::DataLoss(text);
}

Status UartBus::Read(std::uint8_t reg, std::span<std::uint8_t> out) {
  if (out.empty() || out.size() > kMaxTransfer) {
    return Status::InvalidArgument("read of " + std::to_string(out.size()) +
                                   " bytes: 1 ... 128 per transaction");
  }
  const std::string what = "read of " + std::to_string(out.size()) + " bytes at " + Hex(reg);
  PLEXUS_RETURN_IF_ERROR(
      Transact(what, EncodeRead(reg, static_cast<std::uint8_t>(out.size())), out.size()));
  std::memcpy(out.data(), received_.data() + 2, out.size());
  return Status::Ok();
}

Status UartBus::Write(std::uint8_t reg, std::span<const std::uint8_t> data) {
  if (data.empty() || data.size() > kMaxTransfer) {
    return Status::InvalidArgument("write of " + std::to_string(data.size()) +
                                   " bytes: 1 ... 128 per transaction");
  }
  const std::string what = "write of " + std::to_string(data.size()) + " bytes at " + Hex(reg);
  return Transact(what, EncodeWrite(reg, data), 0);
}

Status UartBus::WriteWithoutReply(std::uint8_t reg, std::span<const std::uint8_t> data) {
  counts_.bytes_discarded += transport_.Discard();
  return SendChunked(EncodeWrite(reg, data));
}

}  // namespace plexus::hand::bno055
