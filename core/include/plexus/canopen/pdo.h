// File: plexus/canopen/pdo.h
//
// Process data objects (CiA 301 7.2.2, 7.5.2.35-7.5.2.38): mapping entries (index, subindex,
// bit length; at most 64 bits in all, one CAN frame), packing and unpacking values by a map, the
// configuration of one PDO as the SDO writes in the specification's order (invalidate the COB-ID,
// set the transmission type and timers, mapping count 0, the entries, the count, validate), the
// read-back that checks it, and the rules an SDO server applies to such writes.
//
// Example:
//   PLEXUS_ASSIGN_OR_RETURN(PdoMap map, PdoMap::Create({{0x6041, 0, 16}, {0x6064, 0, 32}}));
//   PdoConfig tpdo1{.direction = PdoDirection::kTransmit, .number = 1,
//                   .cob_id = CobId(Service::kTpdo1, 3), .transmission_type = 1, .map = map};
//   PLEXUS_ASSIGN_OR_RETURN(std::vector<SdoWrite> writes, PdoConfigurationWrites(tpdo1));
//   std::array<std::uint64_t, 2> values;
//   if (map.Unpack(frame, values)) position = SignExtend(values[1], 32);
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "plexus/can/frame.h"
#include "plexus/canopen/cob_id.h"
#include "plexus/canopen/od.h"
#include "plexus/canopen/sdo.h"
#include "plexus/result.h"

namespace plexus::canopen {

enum class PdoDirection : std::uint8_t {
  kReceive,   // RPDO: the node receives (master -> drive)
  kTransmit,  // TPDO: the node transmits (drive -> master)
};

inline constexpr int kMaxPdoNumber = 512;
inline constexpr std::size_t kMaxPdoBits = 64;
inline constexpr std::size_t kMaxPdoMappingEntries = 64;

// Communication parameter objects 0x1400 + n - 1 (RPDO) and 0x1800 + n - 1 (TPDO); mapping
// parameter objects 0x1600 + n - 1 and 0x1A00 + n - 1. `number` is 1..512.
constexpr std::uint16_t PdoCommunicationIndex(PdoDirection direction, int number) {
  return static_cast<std::uint16_t>((direction == PdoDirection::kReceive ? 0x1400 : 0x1800) +
                                    number - 1);
}
constexpr std::uint16_t PdoMappingIndex(PdoDirection direction, int number) {
  return static_cast<std::uint16_t>((direction == PdoDirection::kReceive ? 0x1600 : 0x1A00) +
                                    number - 1);
}

// Subindices of the communication parameter.
namespace pdo_communication {
inline constexpr std::uint8_t kCobId = 1;
inline constexpr std::uint8_t kTransmissionType = 2;
inline constexpr std::uint8_t kInhibitTime = 3;  // TPDO, 100 us units
inline constexpr std::uint8_t kEventTimer = 5;   // ms
// Bits of the COB-ID entry.
inline constexpr std::uint32_t kInvalidBit = 0x80000000;
inline constexpr std::uint32_t kNoRtrBit = 0x40000000;
inline constexpr std::uint32_t kExtendedBit = 0x20000000;
}  // namespace pdo_communication

// Transmission types (CiA 301 7.5.2.35, Table 71).
namespace transmission_type {
inline constexpr std::uint8_t kSynchronousAcyclic = 0;
inline constexpr std::uint8_t kEverySync = 1;       // 1..240: every n-th SYNC
inline constexpr std::uint8_t kMaxSyncCount = 240;  // 241..251 reserved
inline constexpr std::uint8_t kRtrSynchronous = 252;
inline constexpr std::uint8_t kRtrEvent = 253;
inline constexpr std::uint8_t kEventManufacturer = 254;
inline constexpr std::uint8_t kEventProfile = 255;
}  // namespace transmission_type

std::string TransmissionTypeText(std::uint8_t type);  // "synchronous, every 2nd SYNC", ...

// The default COB-ID of PDO 1..4 for `node` (the predefined connection set).
std::uint32_t DefaultPdoCobId(PdoDirection direction, int number, NodeId node);

struct PdoMappingEntry {
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  std::uint8_t bits = 0;

  // The value of a mapping subindex: index << 16 | subindex << 8 | bits.
  constexpr std::uint32_t Encode() const {
    return std::uint32_t{index} << 16 | std::uint32_t{subindex} << 8 | bits;
  }
  static constexpr PdoMappingEntry Decode(std::uint32_t value) {
    return {static_cast<std::uint16_t>(value >> 16), static_cast<std::uint8_t>(value >> 8),
            static_cast<std::uint8_t>(value)};
  }
  friend bool operator==(const PdoMappingEntry&, const PdoMappingEntry&) = default;
};

// The raw bits of a signed field of `bits` as a signed value.
std::int64_t SignExtend(std::uint64_t raw, std::size_t bits);

class PdoMap {
 public:
  PdoMap() = default;
  // InvalidArgument when an entry has 0 or more than 64 bits, there are more than 64 entries, or
  // the entries total more than 64 bits; the message lists every entry and its bits.
  static Result<PdoMap> Create(std::span<const PdoMappingEntry> entries);
  static Result<PdoMap> Create(std::initializer_list<PdoMappingEntry> entries) {
    return Create(std::span<const PdoMappingEntry>(entries.begin(), entries.size()));
  }

  std::span<const PdoMappingEntry> entries() const { return {entries_.data(), count_}; }
  std::size_t bits() const { return bits_; }
  std::size_t bytes() const { return (bits_ + 7) / 8; }  // the frame's DLC

  // Writes one value per entry (its low `bits` bits), little-endian from bit 0 of byte 0, into
  // `frame`'s data and DLC. False when `values` does not have one value per entry.
  bool Pack(std::span<const std::uint64_t> values, can::Frame& frame) const;
  // The inverse; false when `values` has the wrong size or the frame is shorter than the map
  // (CiA 301 EMCY 0x8210). Bytes beyond the map are ignored.
  bool Unpack(const can::Frame& frame, std::span<std::uint64_t> values) const;

  friend bool operator==(const PdoMap& a, const PdoMap& b) {
    return std::ranges::equal(a.entries(), b.entries());
  }

 private:
  std::array<PdoMappingEntry, kMaxPdoMappingEntries> entries_{};
  std::size_t count_ = 0;
  std::size_t bits_ = 0;
};

struct PdoConfig {
  PdoDirection direction = PdoDirection::kTransmit;
  int number = 1;
  std::uint32_t cob_id = 0;  // 11-bit identifier, or 29-bit with pdo_communication::kExtendedBit
  std::uint8_t transmission_type = transmission_type::kEventProfile;
  std::optional<std::uint16_t> inhibit_time_100us;  // TPDO only
  std::optional<std::uint16_t> event_timer_ms;
  PdoMap map;
};

// One expedited SDO write (or, read back, the value expected).
struct SdoWrite {
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  std::uint64_t value = 0;
  std::uint8_t size = 0;  // bytes

  SdoData data() const { return SdoData::Unsigned(value, size); }
  friend bool operator==(const SdoWrite&, const SdoWrite&) = default;
};

// InvalidArgument naming the PDO ("TPDO1") for a number outside 1..512, a COB-ID out of range or
// with the invalid bit, a reserved transmission type (241..251), an inhibit time on an RPDO.
Status CheckPdoConfig(const PdoConfig& config);
// The writes of CiA 301 7.5.2.36's procedure, in order: COB-ID with bit 31 set, transmission
// type, inhibit time, event timer, mapping count 0, each entry, the count, the COB-ID valid.
Result<std::vector<SdoWrite>> PdoConfigurationWrites(const PdoConfig& config);
// What reading back must give once configured: the COB-ID, transmission type, timers, count and
// entries.
Result<std::vector<SdoWrite>> PdoReadBack(const PdoConfig& config);
// FailedPrecondition naming node, PDO, object and both values when `actual` is not `expected`'s
// value (a COB-ID's bit 30, no RTR, is the device's to set and is not compared).
Status CheckPdoReadBack(NodeId node, const PdoConfig& config, const SdoWrite& expected,
                        std::uint64_t actual);

// The server's rules for SDO writes to PDO parameters (CiA 301 7.5.2.35-7.5.2.38), as the abort
// code to send, or 0 (also for any other object): mapping entries only while the PDO is invalid
// and its count is 0 (0x06010000), of objects that exist (0x06020000) and may be mapped in that
// direction with their length (0x06040041); a count whose entries exceed 64 bits (0x06040042);
// a valid PDO's identifier not changed, an 11-bit identifier not above 0x7FF, no reserved
// transmission type (each 0x06090030).
std::uint32_t CheckPdoParameterWrite(const ObjectDictionary& dictionary, std::uint16_t index,
                                     std::uint8_t subindex, const SdoData& data);

}  // namespace plexus::canopen
