// The neck IMU's serial protocol (plugins/neck/imu_link/imu_protocol.cpp) on arbitrary byte
// streams, as the host's driver and the simulated board receive them. Byte 0: bit 0 chooses the
// receiver (0 host, 1 board), bit 1 whether a quiet gap (Gap()) follows every Feed(), the other
// bits how many bytes each Feed() call gets (1 to 64); the rest is the stream.
// Checked, as imu_protocol.h promises: every byte ends up in exactly one event but the 0x00, '\r'
// and '\n' between frames and lines (and, at the board's end, the bytes it ignores); each fault
// names its byte offset; without gaps the events do not depend on how the stream was cut; a
// frame re-encodes to bytes that receive back to it; a sample converts to finite SI values.
#include <cmath>
#include <string_view>
#include <variant>
#include <vector>

#include "fuzz_support.h"
#include "neck/imu_link/imu_protocol.h"

namespace {

namespace imu = plexus::neck::imu;
using plexus::fuzz::Broken;

std::vector<imu::StreamEvent> Receive(imu::Receiver receiver, std::string_view stream,
                                      std::size_t chunk, bool gaps) {
  imu::StreamReceiver receiving(receiver);
  std::vector<imu::StreamEvent> events;
  for (std::size_t at = 0; at < stream.size(); at += chunk) {
    receiving.Feed(stream.substr(at, chunk), events);
    if (gaps) receiving.Gap(events);
  }
  if (receiving.offset() != stream.size()) Broken("offset() is not the number of bytes fed");
  receiving.Restart(events);
  if (receiving.pending()) Broken("pending after Restart()");
  return events;
}

std::uint64_t OffsetOf(const imu::StreamEvent& event) {
  return std::visit([](const auto& e) { return e.offset; }, event);
}

void CheckAccounting(imu::Receiver receiver, std::string_view stream,
                     const std::vector<imu::StreamEvent>& events) {
  std::vector<int> owners(stream.size(), 0);
  const auto own = [&](std::uint64_t begin, std::uint64_t end) {
    if (end > stream.size() || begin >= end) Broken("an event outside the stream");
    for (std::uint64_t i = begin; i < end; ++i) {
      if (owners[i]++ != 0) Broken("byte " + std::to_string(i) + " is in two events");
    }
  };
  for (const imu::StreamEvent& event : events) {
    const std::uint64_t offset = OffsetOf(event);
    if (const auto* fault = std::get_if<imu::StreamFault>(&event)) {
      if (!fault->message.starts_with("byte " + std::to_string(offset) + ": ")) {
        Broken("a fault message that does not start with its offset: " + fault->message);
      }
      own(offset, offset + fault->bytes);
    } else if (std::holds_alternative<imu::ReceivedRequest>(event)) {
      own(offset, offset + 1);
    } else if (std::holds_alternative<imu::ReceivedFrame>(event)) {
      const std::size_t end = stream.find('\0', offset);
      if (end == std::string_view::npos) Broken("a frame without its delimiter");
      own(offset, end + 1);
    } else {
      const std::size_t end = stream.find('\n', offset);
      if (end == std::string_view::npos) Broken("a line without its newline");
      own(offset, end + 1);
    }
  }
  for (std::size_t i = 0; i < stream.size(); ++i) {
    const auto byte = static_cast<std::uint8_t>(stream[i]);
    const bool separator = byte == 0 || byte == '\r' || byte == '\n';
    const bool ignored = receiver == imu::Receiver::kBoard && byte > imu::kMaxEncodedSize;
    if (owners[i] == 0 && !separator && !ignored) {
      Broken("byte " + std::to_string(i) + " is in no event");
    }
  }
}

void CheckFrame(imu::Receiver receiver, const imu::Frame& frame) {
  const std::string wire = imu::Encode(frame);
  if (wire.size() > imu::kMaxEncodedSize + 1) Broken("Encode wrote a frame too long");
  const std::vector<imu::StreamEvent> events = Receive(receiver, wire, wire.size(), false);
  if (events.size() != 1 || !std::holds_alternative<imu::ReceivedFrame>(events[0]) ||
      std::get<imu::ReceivedFrame>(events[0]).frame != frame) {
    Broken("Encode's bytes do not receive back to their frame");
  }
  if (const auto* sample = std::get_if<imu::Sample>(&frame.message)) {
    for (const imu::MagAxes axes : {imu::MagAxes::kBodyFrame, imu::MagAxes::kSparkfunLegacy}) {
      const imu::SiSample si = imu::ToSi(*sample, {0, 128, 255}, axes);
      for (const auto* v : {&si.specific_force, &si.angular_velocity, &si.magnetic_field}) {
        for (const double x : *v) {
          if (!std::isfinite(x)) Broken("a sample that converts to a value not finite");
        }
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return -1;
  const imu::Receiver receiver = (data[0] & 1) != 0 ? imu::Receiver::kBoard : imu::Receiver::kHost;
  const bool gaps = (data[0] & 2) != 0;
  const std::size_t chunk = (data[0] >> 2) + 1u;
  const std::string_view stream = plexus::fuzz::AsText(data + 1, size - 1);

  const std::vector<imu::StreamEvent> events = Receive(receiver, stream, chunk, gaps);
  CheckAccounting(receiver, stream, events);
  if (!gaps && Receive(receiver, stream, stream.size() + 1, false) != events) {
    Broken("the events depend on how the stream is cut into Feed() calls");
  }
  for (const imu::StreamEvent& event : events) {
    if (const auto* frame = std::get_if<imu::ReceivedFrame>(&event))
      CheckFrame(receiver, frame->frame);
  }
  return 0;
}
