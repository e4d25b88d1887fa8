// The CANopen frame describer (core/src/canopen/describe.cpp, DescribeFrame), what `plexus can
// decode` prints, on arbitrary frames, any DLC included. Byte 0: bit 0 the EMCY profile (CiA 301
// or iPOS), bit 1 a PDO map follows: a count (1 byte, at most 8 entries), then per entry index
// (2, little-endian), subindex and bits, then the PDO's COB-ID (2); the rest is a frame stream
// (frame_stream.h). Checked, as describe.h promises: every frame gets one non-empty line of
// printable characters (no newline, no control character from the frame's bytes); a frame
// whose DLC is not what its service needs (an SDO frame's 8) is described as malformed.
#include <algorithm>
#include <string>
#include <vector>

#include "frame_stream.h"
#include "fuzz_support.h"
#include "plexus/canopen/cob_id.h"
#include "plexus/canopen/describe.h"

namespace {

namespace can = plexus::can;
namespace canopen = plexus::canopen;
using plexus::fuzz::Broken;

std::string FrameText(const can::Frame& frame) {
  std::string text = "id " + std::to_string(frame.id) + (frame.extended ? " ext" : "") +
                     (frame.remote ? " rtr" : "") + (frame.error ? " err" : "") + " dlc " +
                     std::to_string(frame.dlc) + ":";
  for (int i = 0; i < can::kMaxDataLength; ++i) text += " " + std::to_string(frame.data[i]);
  return text;
}

bool IsSdo(const can::Frame& frame) {
  if (frame.extended || frame.error || frame.remote) return false;
  const std::optional<canopen::CobIdParts> parts = canopen::SplitCobId(frame.id);
  return parts && (parts->service == canopen::Service::kSdoRequest ||
                   parts->service == canopen::Service::kSdoResponse);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return -1;
  canopen::DescribeOptions options;
  options.emcy_profile =
      (data[0] & 1) != 0 ? canopen::EmcyProfile::kCiA301 : canopen::EmcyProfile::kTechnosoftIpos;
  std::size_t at = 1;
  std::vector<canopen::DescribedPdo> pdos;
  if ((data[0] & 2) != 0 && at < size) {
    const std::size_t count = data[at++] % 9;
    std::vector<canopen::PdoMappingEntry> entries;
    for (std::size_t i = 0; i < count && at + 4 <= size; ++i, at += 4) {
      entries.push_back(
          {static_cast<std::uint16_t>(data[at] | data[at + 1] << 8), data[at + 2], data[at + 3]});
    }
    if (at + 2 <= size) {
      const auto cob_id = static_cast<std::uint32_t>((data[at] | data[at + 1] << 8) & 0x7FF);
      at += 2;
      plexus::Result<canopen::PdoMap> map = canopen::PdoMap::Create(entries);
      if (map.ok()) pdos.push_back({cob_id, *std::move(map)});
    }
  }
  options.pdo_maps = pdos;

  plexus::fuzz::FrameStream stream({data + at, size - at}, {.any_dlc = true});
  while (std::optional<plexus::fuzz::StreamFrame> next = stream.Next()) {
    const can::Frame& frame = next->frame;
    const std::string line = canopen::DescribeFrame(frame, options);
    if (line.empty()) Broken("an empty description of " + FrameText(frame));
    for (char c : line) {
      const auto byte = static_cast<unsigned char>(c);
      if (byte < 0x20 || byte == 0x7F) {
        Broken("the description of " + FrameText(frame) + " has the control character " +
               std::to_string(byte) + ": " + line);
      }
    }
    const bool mapped =
        std::any_of(pdos.begin(), pdos.end(), [&](const canopen::DescribedPdo& pdo) {
          return !frame.extended && pdo.cob_id == frame.id;
        });
    if (IsSdo(frame) && !mapped && frame.dlc != 8 && line.find("malformed:") == std::string::npos) {
      Broken("an SDO frame of DLC " + std::to_string(frame.dlc) +
             " not described as malformed: " + line);
    }
  }
  return 0;
}
