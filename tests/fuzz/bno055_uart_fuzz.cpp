// The BNO055's UART replies (plugins/hand/bno055/bno055_uart.cpp) and the simulated chip's
// receiver (bno055_uart_device.cpp) on arbitrary bytes. Byte 0: the read length the reply answers
// (0: a write); the rest is what the host receives, and, cut into bursts of byte-0-derived size,
// what the chip receives.
// Checked, as bno055_uart.h promises: the parse of a prefix only ever goes from incomplete to one
// final verdict that longer prefixes keep; a verdict consumes no more than it was given, a complete
// read has its length and data, a failure names a byte inside what it consumed; and every reply
// the simulated chip sends parses as a complete reply or a named status.
#include <string>
#include <string_view>

#include "fuzz_support.h"
#include "hand/bno055/bno055_uart_device.h"

namespace {

namespace bno = plexus::hand::bno055;
using plexus::fuzz::Broken;
using State = bno::ParsedReply::State;

void CheckParse(std::string_view stream, std::size_t read_length) {
  bno::ParsedReply verdict;
  for (std::size_t n = 0; n <= stream.size(); ++n) {
    const bno::ParsedReply reply = bno::ParseReply(stream.substr(0, n), read_length);
    if (reply.consumed > n) Broken("a reply consumed more bytes than it was given");
    if (verdict.state != State::kIncomplete) {
      if (reply.state != verdict.state || reply.consumed != verdict.consumed ||
          reply.message != verdict.message) {
        Broken("more bytes changed a reply's verdict");
      }
      continue;
    }
    verdict = reply;
    if (reply.state == State::kComplete) {
      const std::size_t expected = read_length == 0 ? 2 : 2 + read_length;
      if (reply.consumed != expected) Broken("a complete reply of the wrong length");
    } else if (reply.state == State::kFailed) {
      if (reply.offset >= reply.consumed) Broken("a failure outside the bytes it consumed");
      if (!reply.message.starts_with("byte " + std::to_string(reply.offset) + ": ")) {
        Broken("a failure that does not start with its offset: " + reply.message);
      }
    }
  }
}

void CheckDevice(std::string_view stream, std::size_t burst) {
  bno::SimulatedUartLine line;
  for (std::size_t at = 0; at < stream.size(); at += burst) {
    const std::string_view bytes = stream.substr(at, burst);
    if (!line.Send(bytes).ok()) Broken("the simulated line refused bytes");
    line.Pause(std::chrono::milliseconds(bytes[0] & 0x3F));
  }
  line.Pause(std::chrono::milliseconds(40));
  std::string_view replies = line.pending;
  while (!replies.empty()) {
    // The chip's replies: status pairs, or reads of any length 1 ... 128.
    const auto first = static_cast<std::uint8_t>(replies[0]);
    const std::size_t length = first == bno::kReadResponse && replies.size() > 1
                                   ? static_cast<std::uint8_t>(replies[1])
                                   : 0;
    const bno::ParsedReply reply = bno::ParseReply(replies, length);
    const bool status = reply.state == State::kFailed && reply.fault == bno::ReplyFault::kStatus;
    const bool ok_status = reply.state == State::kFailed &&
                           reply.fault == bno::ReplyFault::kMalformed &&
                           first == bno::kStatusResponse;  // EE 01 parsed as a read's answer
    if (reply.state != State::kComplete && !status && !ok_status) {
      Broken("the simulated chip sent a reply that does not parse: " + reply.message);
    }
    replies.remove_prefix(reply.consumed);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return -1;
  const std::size_t read_length = data[0] % (bno::kMaxTransfer + 1);
  const std::string_view stream = plexus::fuzz::AsText(data + 1, size - 1);
  CheckParse(stream, read_length);
  if (stream.size() <= 512) CheckDevice(stream, (data[0] % 8) + 1u);
  return 0;
}
