// File: tests/fuzz/frame_stream.h
//
// The byte form in which the CAN and CANopen fuzz targets (canopen_describe, sdo_server,
// ipos_sim) read a sequence of frames, and fuzz_seeds writes the repository's candump logs. One
// record per frame:
//   flags (1): bits 0-3 the DLC (above 8: 8, unless the target takes any DLC), bit 4 extended,
//              bit 5 remote, bit 6 error frame, bit 7 a time step follows
//   id (2, little-endian, masked to 11 bits; 4 and 29 bits for an extended or error frame)
//   step (1, only with bit 7): how many of the target's time units pass before the frame
//   data (the DLC's bytes, at most 8; none for a remote frame)
// A record cut short ends the stream. Compact and total, so that most mutations are frames.
//
// Example:
//   plexus::fuzz::FrameStream stream({data, size}, {.any_dlc = false});
//   while (std::optional<plexus::fuzz::StreamFrame> next = stream.Next()) {
//     now += next->steps * kUnitNs;
//     server.Handle(next->frame, now);
//   }
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "plexus/can/frame.h"

namespace plexus::fuzz {

inline constexpr std::uint8_t kStreamExtended = 0x10;
inline constexpr std::uint8_t kStreamRemote = 0x20;
inline constexpr std::uint8_t kStreamError = 0x40;
inline constexpr std::uint8_t kStreamStep = 0x80;

struct StreamFrame {
  can::Frame frame;
  std::uint8_t steps = 0;
};

struct FrameStreamOptions {
  // DLCs 9-15 stay as they are (frames no backend delivers, for code that takes any frame).
  bool any_dlc = false;
};

class FrameStream {
 public:
  FrameStream(std::span<const std::uint8_t> bytes, FrameStreamOptions options)
      : bytes_(bytes), options_(options) {}

  std::optional<StreamFrame> Next() {
    if (!Has(1)) return std::nullopt;
    const std::uint8_t flags = bytes_[at_++];
    StreamFrame next;
    can::Frame& frame = next.frame;
    frame.extended = (flags & kStreamExtended) != 0;
    frame.remote = (flags & kStreamRemote) != 0;
    frame.error = (flags & kStreamError) != 0;
    const std::uint8_t dlc = flags & 0x0F;
    frame.dlc = options_.any_dlc ? dlc : std::min(dlc, can::kMaxDataLength);
    const std::size_t id_bytes = frame.extended || frame.error ? 4 : 2;
    if (!Has(id_bytes)) return std::nullopt;
    std::uint32_t id = 0;
    for (std::size_t i = 0; i < id_bytes; ++i) id |= std::uint32_t{bytes_[at_++]} << (8 * i);
    frame.id = id & (id_bytes == 4 ? can::kMaxExtendedId : can::kMaxStandardId);
    if (flags & kStreamStep) {
      if (!Has(1)) return std::nullopt;
      next.steps = bytes_[at_++];
    }
    const std::size_t data_bytes = frame.remote ? 0 : std::min(frame.dlc, can::kMaxDataLength);
    if (!Has(data_bytes)) return std::nullopt;
    std::copy_n(bytes_.begin() + at_, data_bytes, frame.data.begin());
    at_ += data_bytes;
    return next;
  }

 private:
  bool Has(std::size_t count) const { return bytes_.size() - at_ >= count; }

  std::span<const std::uint8_t> bytes_;
  FrameStreamOptions options_;
  std::size_t at_ = 0;
};

// The record of `frame` after `steps` time units (steps > 255 are written as 255).
inline void AppendStreamFrame(const can::Frame& frame, std::uint64_t steps,
                              std::vector<std::uint8_t>& out) {
  std::uint8_t flags = std::min(frame.dlc, std::uint8_t{0x0F});
  if (frame.extended) flags |= kStreamExtended;
  if (frame.remote) flags |= kStreamRemote;
  if (frame.error) flags |= kStreamError;
  if (steps > 0) flags |= kStreamStep;
  out.push_back(flags);
  const std::size_t id_bytes = frame.extended || frame.error ? 4 : 2;
  for (std::size_t i = 0; i < id_bytes; ++i) {
    out.push_back(static_cast<std::uint8_t>(frame.id >> (8 * i)));
  }
  if (steps > 0) out.push_back(static_cast<std::uint8_t>(std::min<std::uint64_t>(steps, 255)));
  if (!frame.remote) {
    out.insert(out.end(), frame.data.begin(),
               frame.data.begin() + std::min(frame.dlc, can::kMaxDataLength));
  }
}

}  // namespace plexus::fuzz
