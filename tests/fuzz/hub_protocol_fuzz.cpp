// The hand's sensor hub protocol (plugins/hand/sensor_hub/hub_protocol.cpp) on arbitrary bytes,
// as the host's driver and the simulated hub take them. Byte 0: bit 0 chooses the sender whose
// frames are taken (0 the hub, 1 the host), bit 1 whether the rest is one UDP datagram
// (DecodeFrame) or a serial stream (StreamReceiver), the other bits how many bytes each Feed()
// call gets (1 to 64) and, in stream mode, whether a quiet gap (Gap()) follows each (bit 7).
// Checked, as hub_protocol.h promises: every error names a byte offset inside the frame and
// starts "frame byte OFFSET ("; every stream byte but the 0x00 delimiters ends up in exactly one
// event, each fault starting "byte OFFSET: "; without gaps the events do not depend on how the
// stream was cut; a decoded frame encodes to bytes that decode back to it; its sensors convert to
// finite SI values.
#include <cmath>
#include <string_view>
#include <variant>
#include <vector>

#include "fuzz_support.h"
#include "hand/sensor_hub/hub_protocol.h"

namespace {

namespace hub = plexus::hand::hub;
using plexus::fuzz::Broken;

void CheckFrame(hub::Sender sender, const hub::Frame& frame) {
  const std::string raw = hub::EncodeRaw(frame);
  if (raw.size() > hub::kMaxFrameSize) Broken("EncodeRaw wrote a frame too long");
  const hub::Decoded again = hub::DecodeFrame(raw, sender);
  if (!again.ok || again.frame != frame) Broken("EncodeRaw's bytes do not decode to their frame");
  if (const auto* imu = std::get_if<hub::ImuFrame>(&frame.message)) {
    for (std::size_t i = 0; i < imu->count; ++i) {
      const hub::SiReading si = hub::ToSi(imu->entries[i]);
      for (const auto* v : {&si.specific_force, &si.angular_velocity, &si.magnetic_field}) {
        for (const double x : *v) {
          if (!std::isfinite(x)) Broken("a sensor that converts to a value not finite");
        }
      }
    }
  }
}

void CheckDatagram(hub::Sender sender, std::string_view raw) {
  const hub::Decoded decoded = hub::DecodeFrame(raw, sender);
  if (decoded.ok) {
    CheckFrame(sender, decoded.frame);
    return;
  }
  const hub::DecodeError& error = decoded.error;
  if (error.offset > raw.size()) Broken("an error offset past the frame's end");
  if (!error.message.starts_with("frame byte " + std::to_string(error.offset) + " (")) {
    Broken("an error that does not start with its offset: " + error.message);
  }
  if (error.field.empty()) Broken("an error that names no field");
}

std::vector<hub::StreamEvent> Receive(hub::Sender sender, std::string_view stream,
                                      std::size_t chunk, bool gaps) {
  hub::StreamReceiver receiver(sender);
  std::vector<hub::StreamEvent> events;
  for (std::size_t at = 0; at < stream.size(); at += chunk) {
    receiver.Feed(stream.substr(at, chunk), events);
    if (gaps) receiver.Gap(events);
  }
  if (receiver.offset() != stream.size()) Broken("offset() is not the number of bytes fed");
  receiver.Restart(events);
  if (receiver.pending()) Broken("pending after Restart()");
  return events;
}

void CheckAccounting(std::string_view stream, const std::vector<hub::StreamEvent>& events) {
  std::vector<int> owners(stream.size(), 0);
  for (const hub::StreamEvent& event : events) {
    std::uint64_t begin = 0;
    std::uint64_t end = 0;
    if (const auto* fault = std::get_if<hub::StreamFault>(&event)) {
      if (!fault->message.starts_with("byte " + std::to_string(fault->offset) + ": ")) {
        Broken("a fault message that does not start with its offset: " + fault->message);
      }
      begin = fault->offset;
      end = fault->offset + fault->bytes;
    } else {
      begin = std::get<hub::ReceivedFrame>(event).offset;
      const std::size_t zero = stream.find('\0', begin);
      if (zero == std::string_view::npos) Broken("a frame without its delimiter");
      end = zero + 1;
    }
    if (end > stream.size() || begin >= end) Broken("an event outside the stream");
    for (std::uint64_t i = begin; i < end; ++i) {
      if (owners[i]++ != 0) Broken("byte " + std::to_string(i) + " is in two events");
    }
  }
  for (std::size_t i = 0; i < stream.size(); ++i) {
    if (owners[i] == 0 && stream[i] != '\0')
      Broken("byte " + std::to_string(i) + " is in no event");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return -1;
  const hub::Sender sender = (data[0] & 1) != 0 ? hub::Sender::kHost : hub::Sender::kHub;
  const std::string_view rest = plexus::fuzz::AsText(data + 1, size - 1);
  if ((data[0] & 2) != 0) {
    CheckDatagram(sender, rest);
    return 0;
  }
  const std::size_t chunk = ((data[0] >> 2) & 31) + 1u;
  const bool gaps = (data[0] & 0x80) != 0;
  const std::vector<hub::StreamEvent> events = Receive(sender, rest, chunk, gaps);
  CheckAccounting(rest, events);
  if (!gaps && Receive(sender, rest, rest.size() + 1, false) != events) {
    Broken("the events depend on how the stream is cut into Feed() calls");
  }
  for (const hub::StreamEvent& event : events) {
    if (const auto* frame = std::get_if<hub::ReceivedFrame>(&event))
      CheckFrame(sender, frame->frame);
  }
  return 0;
}
