// The SDO server (core/src/canopen/sdo_server.cpp) of node 1 over a small object dictionary, on
// arbitrary frame sequences (frame_stream.h; a time unit is 1 ms, the transfer timeout 50 ms;
// Poll() runs before each frame). The dictionary has one object of each kind the server treats
// apart: const, read-only, write-only, ranged, strings up to kSdoMaxBytes, 64-bit, REAL32 and
// the parameters of RPDO1 and TPDO1. Checked, as sdo_server.h promises: a response only to a
// request (an 11-bit data frame on 0x601), always on 0x581 with 8 bytes; every request is
// answered, or counted as malformed, or is the client's abort; a request of another DLC is
// counted and not answered; every abort the server sends carries a CiA 301 code and is counted;
// Poll() aborts only a transfer in flight, with 0x05040000, and ends it; an expedited download
// the server confirms is in the dictionary, and an expedited upload is the dictionary's value.
#include <algorithm>
#include <string>

#include "frame_stream.h"
#include "fuzz_support.h"
#include "plexus/canopen/od.h"
#include "plexus/canopen/sdo_server.h"

namespace {

namespace can = plexus::can;
namespace canopen = plexus::canopen;
namespace cmd = plexus::canopen::sdo_command;
using canopen::Access;
using canopen::DataType;
using plexus::fuzz::Broken;

constexpr canopen::NodeId kNode = 1;
constexpr plexus::TimeNs kUnitNs = 1'000'000;
constexpr plexus::TimeNs kTimeoutNs = 50 * kUnitNs;

canopen::ObjectDictionary Dictionary() {
  canopen::ObjectDictionary od;
  const canopen::ObjectSpec objects[] = {
      {.index = 0x1000, .type = DataType::kUnsigned32, .access = Access::kConst, .value = 0x20192},
      {.index = 0x1008,
       .type = DataType::kVisibleString,
       .access = Access::kConst,
       .text = "iPOS4808 MX-CAN"},
      {.index = 0x1017, .type = DataType::kUnsigned16, .access = Access::kReadWrite},
      {.index = 0x1400, .type = DataType::kUnsigned8, .access = Access::kConst, .value = 2},
      {.index = 0x1400, .subindex = 1, .type = DataType::kUnsigned32, .value = 0x201},
      {.index = 0x1400, .subindex = 2, .type = DataType::kUnsigned8, .value = 255},
      {.index = 0x1600, .type = DataType::kUnsigned8, .value = 1},
      {.index = 0x1600, .subindex = 1, .type = DataType::kUnsigned32, .value = 0x60400010},
      {.index = 0x1600, .subindex = 2, .type = DataType::kUnsigned32},
      {.index = 0x1800, .type = DataType::kUnsigned8, .access = Access::kConst, .value = 5},
      {.index = 0x1800, .subindex = 1, .type = DataType::kUnsigned32, .value = 0x181},
      {.index = 0x1800, .subindex = 2, .type = DataType::kUnsigned8, .value = 1},
      {.index = 0x1800, .subindex = 3, .type = DataType::kUnsigned16},
      {.index = 0x1800, .subindex = 5, .type = DataType::kUnsigned16},
      {.index = 0x1A00, .type = DataType::kUnsigned8, .value = 1},
      {.index = 0x1A00, .subindex = 1, .type = DataType::kUnsigned32, .value = 0x60410010},
      {.index = 0x1A00, .subindex = 2, .type = DataType::kUnsigned32},
      {.index = 0x2000, .type = DataType::kUnsigned64},
      {.index = 0x2001, .type = DataType::kReal32},
      {.index = 0x2002, .type = DataType::kOctetString, .capacity = canopen::kSdoMaxBytes},
      {.index = 0x2003, .type = DataType::kBoolean},
      {.index = 0x2100, .type = DataType::kVisibleString, .capacity = 40},
      {.index = 0x6040,
       .type = DataType::kUnsigned16,
       .access = Access::kWriteOnly,
       .pdo_mappable = true},
      {.index = 0x6041,
       .type = DataType::kUnsigned16,
       .access = Access::kReadOnly,
       .pdo_mappable = true,
       .value = 0x0237},
      {.index = 0x6060,
       .type = DataType::kInteger8,
       .pdo_mappable = true,
       .minimum = -5,
       .maximum = 10},
      {.index = 0x6064,
       .type = DataType::kInteger32,
       .access = Access::kReadOnly,
       .pdo_mappable = true},
      {.index = 0x607D, .subindex = 1, .type = DataType::kInteger32, .value = -1000},
  };
  for (const canopen::ObjectSpec& object : objects) {
    const plexus::Status added = od.Add(object);
    if (!added.ok()) Broken("the fuzz dictionary does not build: " + added.message());
  }
  return od;
}

bool IsRequest(const can::Frame& frame) {
  return !frame.extended && !frame.remote && !frame.error &&
         frame.id == canopen::CobId(canopen::Service::kSdoRequest, kNode);
}

void CheckResponse(const can::Frame& response) {
  if (response.extended || response.remote || response.error ||
      response.id != canopen::CobId(canopen::Service::kSdoResponse, kNode) || response.dlc != 8) {
    Broken("a response that is not an 8-byte frame on 0x581");
  }
}

bool IsAbort(const can::Frame& response) { return cmd::Specifier(response.data[0]) == cmd::kAbort; }

void CheckAbortCode(const can::Frame& abort) {
  if (canopen::SdoAbortText(canopen::SdoPayload(abort)).empty()) {
    Broken("an abort with " + canopen::SdoAbortDescription(canopen::SdoPayload(abort)));
  }
}

std::string Bytes(std::span<const std::uint8_t> bytes) {
  std::string text;
  for (std::uint8_t byte : bytes) text += " " + std::to_string(byte);
  return text;
}

// What an expedited transfer carried: byte 0's n and s bits say how many of bytes 4..7.
std::span<const std::uint8_t> ExpeditedBytes(const can::Frame& frame) {
  const std::uint8_t byte0 = frame.data[0];
  const std::size_t size = byte0 & cmd::kSizeBit ? 4 - (byte0 >> 2 & 3) : 4;
  return {frame.data.data() + 4, size};
}

void CheckStored(const canopen::ObjectDictionary& od, const can::Frame& frame,
                 std::span<const std::uint8_t> expected, const char* what) {
  const canopen::ObjectEntry* entry =
      od.Find(canopen::SdoIndex(frame), canopen::SdoSubindex(frame));
  if (entry == nullptr) Broken(std::string(what) + " an object that does not exist");
  const std::span<const std::uint8_t> stored = entry->value.bytes();
  if (!std::equal(stored.begin(), stored.end(), expected.begin(), expected.end())) {
    Broken(std::string(what) + " object " + std::to_string(entry->spec.index) +
           ": the dictionary has" + Bytes(stored) + ", the frame" + Bytes(expected));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  canopen::ObjectDictionary od = Dictionary();
  canopen::SdoServer server(kNode, &od, kTimeoutNs);
  plexus::TimeNs now = 0;
  plexus::fuzz::FrameStream stream({data, size}, {});
  while (std::optional<plexus::fuzz::StreamFrame> next = stream.Next()) {
    now += next->steps * kUnitNs;
    const bool was_busy = server.busy();
    const canopen::SdoServerCounters before_poll = server.counters();
    if (std::optional<can::Frame> abort = server.Poll(now)) {
      CheckResponse(*abort);
      if (!was_busy || !IsAbort(*abort) ||
          canopen::SdoPayload(*abort) != canopen::sdo_abort::kTimedOut || server.busy()) {
        Broken("Poll() sends something else than the timeout abort of a transfer in flight");
      }
      if (server.counters().timeouts != before_poll.timeouts + 1 ||
          server.counters().aborts_sent != before_poll.aborts_sent + 1) {
        Broken("a timeout abort not counted");
      }
    }

    const can::Frame& frame = next->frame;
    const canopen::SdoServerCounters before = server.counters();
    const std::optional<can::Frame> response = server.Handle(frame, now);
    const canopen::SdoServerCounters& after = server.counters();
    if (!IsRequest(frame)) {
      if (response) Broken("a response to a frame on 0x" + std::to_string(frame.id));
      if (after.requests != before.requests) Broken("a frame on another COB-ID counted");
      continue;
    }
    if (after.requests != before.requests + 1) Broken("a request not counted");
    const bool malformed = after.malformed == before.malformed + 1;
    if (frame.dlc != 8 && (response || !malformed)) {
      Broken("a request of DLC " + std::to_string(frame.dlc) + " answered or not counted");
    }
    const bool client_abort = cmd::Specifier(frame.data[0]) == cmd::kAbort;
    if (!response) {
      if (!malformed && !client_abort) Broken("a request neither answered nor counted");
      continue;
    }
    CheckResponse(*response);
    const bool sent_abort = after.aborts_sent == before.aborts_sent + 1;
    if (IsAbort(*response) != sent_abort) Broken("an abort sent and aborts_sent disagree");
    if (sent_abort) {
      CheckAbortCode(*response);
      if (server.busy()) Broken("a transfer goes on after the server aborted it");
      continue;
    }
    const std::uint8_t specifier = cmd::Specifier(frame.data[0]);
    const bool expedited = (frame.data[0] & cmd::kExpeditedBit) != 0;
    if (specifier == cmd::kInitiateDownload && expedited) {
      if (after.downloads != before.downloads + 1) Broken("a confirmed download not counted");
      CheckStored(od, frame, ExpeditedBytes(frame), "an expedited download to");
    }
    if (specifier == cmd::kInitiateUpload && (response->data[0] & cmd::kExpeditedBit) != 0) {
      CheckStored(od, frame, ExpeditedBytes(*response), "an expedited upload of");
    }
  }
  return 0;
}
