// The PneuNet rig's serial line protocol (plugins/pneunet/rig_driver/rig_protocol.cpp) on
// arbitrary byte streams, as the host's driver and the board's firmware receive them. Byte 0:
// bit 0 chooses the receiver (0 host, 1 board), the other bits how many bytes each Feed() call
// gets (1 to 128), so that lines are cut between calls at every place; the rest is the stream.
// Checked, as rig_protocol.h promises: every byte ends up in exactly one frame or one fault but
// the "\r" and "\n" between lines; each fault names its byte offset; the frames do not depend on
// how the stream was cut; a frame re-encodes to a line that frames back to it.
#include <string_view>
#include <variant>
#include <vector>

#include "fuzz_support.h"
#include "pneunet/rig_driver/rig_protocol.h"

namespace {

namespace rig = plexus::pneunet::rig;
using plexus::fuzz::Broken;

std::vector<rig::StreamEvent> Frame(rig::Receiver receiver, std::string_view stream,
                                    std::size_t chunk) {
  rig::LineFramer framer(receiver);
  std::vector<rig::StreamEvent> events;
  for (std::size_t at = 0; at < stream.size(); at += chunk) {
    framer.Feed(stream.substr(at, chunk), events);
  }
  if (framer.offset() != stream.size()) Broken("offset() is not the number of bytes fed");
  framer.Restart(events);
  return events;
}

std::vector<rig::ReceivedFrame> Frames(const std::vector<rig::StreamEvent>& events) {
  std::vector<rig::ReceivedFrame> frames;
  for (const rig::StreamEvent& event : events) {
    if (const auto* frame = std::get_if<rig::ReceivedFrame>(&event)) frames.push_back(*frame);
  }
  return frames;
}

void CheckAccounting(std::string_view stream, const std::vector<rig::StreamEvent>& events) {
  std::vector<int> owners(stream.size(), 0);
  const auto own = [&](std::uint64_t begin, std::uint64_t end) {
    if (end > stream.size() || begin >= end) Broken("an event outside the stream");
    for (std::uint64_t i = begin; i < end; ++i) {
      if (owners[i]++ != 0) Broken("byte " + std::to_string(i) + " is in two events");
    }
  };
  for (const rig::StreamEvent& event : events) {
    if (const auto* fault = std::get_if<rig::StreamFault>(&event)) {
      if (!fault->message.starts_with("byte " + std::to_string(fault->offset) + ": ")) {
        Broken("a fault message that does not start with its offset: " + fault->message);
      }
      own(fault->offset, fault->offset + fault->bytes);
    } else {
      const auto& frame = std::get<rig::ReceivedFrame>(event);
      // A frame is its line, from its '$' through its '\n'.
      const std::size_t newline = stream.find('\n', frame.offset);
      if (frame.offset >= stream.size() || stream[frame.offset] != '$' ||
          newline == std::string_view::npos) {
        Broken("a frame at byte " + std::to_string(frame.offset) + " that is not a line");
      }
      own(frame.offset, newline + 1);
    }
  }
  for (std::size_t i = 0; i < stream.size(); ++i) {
    if (owners[i] == 0 && stream[i] != '\r' && stream[i] != '\n') {
      Broken("byte " + std::to_string(i) + " is in no frame and no fault");
    }
  }
}

void CheckFrame(rig::Receiver receiver, const rig::Frame& frame) {
  const bool for_host = !std::holds_alternative<rig::DutyCommand>(frame);
  if (for_host != (receiver == rig::Receiver::kHost)) Broken("a frame for the other end");
  const std::string line = rig::Encode(frame);
  if (line.size() > rig::kMaxLineLength + 1) Broken("Encode wrote a line too long: " + line);
  const std::vector<rig::StreamEvent> events = Frame(receiver, line, line.size());
  if (events.size() != 1 || std::get_if<rig::ReceivedFrame>(&events[0]) == nullptr ||
      std::get<rig::ReceivedFrame>(events[0]).frame != frame) {
    Broken("Encode's line does not frame back to its frame: " + line);
  }
  if (const auto* reading = std::get_if<rig::Reading>(&frame)) {
    const rig::Divider divider;
    const std::uint32_t back = rig::OhmsToAdc(rig::AdcToOhms(reading->adc, divider), divider);
    if (back + 1 < reading->adc || back > reading->adc + 1) {
      Broken("OhmsToAdc(AdcToOhms(" + std::to_string(reading->adc) + ")) is " +
             std::to_string(back));
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return -1;
  const rig::Receiver receiver = (data[0] & 1) != 0 ? rig::Receiver::kBoard : rig::Receiver::kHost;
  const std::size_t chunk = (data[0] >> 1) + 1u;
  const std::string_view stream = plexus::fuzz::AsText(data + 1, size - 1);

  const std::vector<rig::StreamEvent> events = Frame(receiver, stream, chunk);
  CheckAccounting(stream, events);
  const std::vector<rig::ReceivedFrame> frames = Frames(events);
  if (Frames(Frame(receiver, stream, stream.size() + 1)) != frames) {
    Broken("the frames depend on how the stream is cut into Feed() calls");
  }
  rig::SequenceTracker tracker;
  for (const rig::ReceivedFrame& frame : frames) {
    CheckFrame(receiver, frame.frame);
    if (const auto* reading = std::get_if<rig::Reading>(&frame.frame)) {
      tracker.Observe(reading->seq);
    } else {
      tracker.Restart();
    }
  }
  return 0;
}
